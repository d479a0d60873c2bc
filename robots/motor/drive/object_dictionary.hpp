#pragma once
// A drive's object dictionary: typed entries with access rights, PDO mappability and an
// optional validator. SDO access goes through sdo_read/sdo_write (with CiA 301 abort codes);
// the drive's own logic uses get/set, which bypass the access rights.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "robots/motor/canopen/sdo_abort.hpp"

namespace motor::drive {

enum class DataType { U8, I8, U16, I16, U32, I32 };
enum class Access { RO, WO, RW, Const };

int size_of(DataType t);  // bytes

struct SdoReadResult {
  std::optional<canopen::SdoAbort> abort;
  uint32_t value = 0;
  uint8_t size = 0;
};

class ObjectDictionary {
 public:
  // Returns an abort when `raw` may not be written; runs after the length and access checks.
  using Validator = std::function<std::optional<canopen::SdoAbort>(uint32_t raw)>;
  // Called after a successful SDO write (e.g. to re-arm a timer or rebuild a PDO).
  using OnWrite = std::function<void(uint32_t raw)>;

  struct Entry {
    uint16_t index = 0;
    uint8_t sub = 0;
    std::string name;
    DataType type = DataType::U32;
    Access access = Access::RW;
    bool mappable = false;
    uint32_t default_value = 0;
    uint32_t value = 0;
    Validator validate;
    OnWrite on_write;
  };

  // Adds an entry (value = default). Throws std::invalid_argument on a duplicate.
  Entry& add(uint16_t index, uint8_t sub, std::string name, DataType type, Access access, uint32_t default_value,
             bool mappable = false);

  const Entry* find(uint16_t index, uint8_t sub) const;
  Entry* find(uint16_t index, uint8_t sub);
  bool has_index(uint16_t index) const;

  SdoReadResult sdo_read(uint16_t index, uint8_t sub) const;
  // `size` 0 means "not indicated by the client": the object's own size is used.
  std::optional<canopen::SdoAbort> sdo_write(uint16_t index, uint8_t sub, uint32_t raw, uint8_t size);

  // The device's own write path for PDO data: validator and on_write run, access rights do not
  // apply (mapping already checked them). Returns the abort a validator raised.
  std::optional<canopen::SdoAbort> local_write(uint16_t index, uint8_t sub, uint32_t raw);

  uint32_t get(uint16_t index, uint8_t sub) const;  // throws std::out_of_range naming the object
  int32_t get_signed(uint16_t index, uint8_t sub) const;
  void set(uint16_t index, uint8_t sub, uint32_t raw);  // masks to the object's size

  // Restores defaults for indices in [first, last] (reset communication: 0x1000-0x1FFF).
  void restore_defaults(uint16_t first, uint16_t last);

  std::vector<const Entry*> entries() const;

 private:
  static uint32_t key(uint16_t index, uint8_t sub) { return (uint32_t{index} << 8) | sub; }
  std::map<uint32_t, Entry> entries_;
};

}  // namespace motor::drive
