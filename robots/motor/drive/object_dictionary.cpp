#include "robots/motor/drive/object_dictionary.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "robots/motor/canopen/pdo.hpp"

namespace motor::drive {

using canopen::SdoAbort;

int size_of(DataType t) {
  switch (t) {
    case DataType::U8:
    case DataType::I8: return 1;
    case DataType::U16:
    case DataType::I16: return 2;
    case DataType::U32:
    case DataType::I32: return 4;
  }
  return 4;
}

namespace {
uint32_t mask_to(DataType t, uint32_t raw) {
  const int n = size_of(t);
  return n >= 4 ? raw : raw & ((1u << (8 * n)) - 1);
}
bool is_signed(DataType t) { return t == DataType::I8 || t == DataType::I16 || t == DataType::I32; }
}  // namespace

ObjectDictionary::Entry& ObjectDictionary::add(uint16_t index, uint8_t sub, std::string name, DataType type,
                                               Access access, uint32_t default_value, bool mappable) {
  auto [it, inserted] = entries_.try_emplace(key(index, sub));
  if (!inserted) throw std::invalid_argument(fmt::format("object 0x{:04X}:{:02X} added twice", index, sub));
  Entry& e = it->second;
  e.index = index;
  e.sub = sub;
  e.name = std::move(name);
  e.type = type;
  e.access = access;
  e.mappable = mappable;
  e.default_value = mask_to(type, default_value);
  e.value = e.default_value;
  return e;
}

const ObjectDictionary::Entry* ObjectDictionary::find(uint16_t index, uint8_t sub) const {
  auto it = entries_.find(key(index, sub));
  return it == entries_.end() ? nullptr : &it->second;
}

ObjectDictionary::Entry* ObjectDictionary::find(uint16_t index, uint8_t sub) {
  auto it = entries_.find(key(index, sub));
  return it == entries_.end() ? nullptr : &it->second;
}

bool ObjectDictionary::has_index(uint16_t index) const {
  auto it = entries_.lower_bound(key(index, 0));
  return it != entries_.end() && it->second.index == index;
}

SdoReadResult ObjectDictionary::sdo_read(uint16_t index, uint8_t sub) const {
  const Entry* e = find(index, sub);
  if (!e) return {has_index(index) ? SdoAbort::NoSubIndex : SdoAbort::NoObject};
  if (e->access == Access::WO) return {SdoAbort::WriteOnly};
  return {std::nullopt, e->value, static_cast<uint8_t>(size_of(e->type))};
}

std::optional<SdoAbort> ObjectDictionary::sdo_write(uint16_t index, uint8_t sub, uint32_t raw, uint8_t size) {
  Entry* e = find(index, sub);
  if (!e) return has_index(index) ? SdoAbort::NoSubIndex : SdoAbort::NoObject;
  if (e->access == Access::RO || e->access == Access::Const) return SdoAbort::ReadOnly;
  const int n = size_of(e->type);
  if (size != 0 && size != n) return SdoAbort::LengthMismatch;
  raw = mask_to(e->type, raw);
  if (e->validate) {
    if (auto abort = e->validate(raw)) return abort;
  }
  e->value = raw;
  if (e->on_write) e->on_write(raw);
  return std::nullopt;
}

std::optional<SdoAbort> ObjectDictionary::local_write(uint16_t index, uint8_t sub, uint32_t raw) {
  Entry* e = find(index, sub);
  if (!e) return has_index(index) ? SdoAbort::NoSubIndex : SdoAbort::NoObject;
  raw = mask_to(e->type, raw);
  if (e->validate) {
    if (auto abort = e->validate(raw)) return abort;
  }
  e->value = raw;
  if (e->on_write) e->on_write(raw);
  return std::nullopt;
}

uint32_t ObjectDictionary::get(uint16_t index, uint8_t sub) const {
  const Entry* e = find(index, sub);
  if (!e) throw std::out_of_range(fmt::format("object 0x{:04X}:{:02X} is not in the dictionary", index, sub));
  return e->value;
}

int32_t ObjectDictionary::get_signed(uint16_t index, uint8_t sub) const {
  const Entry* e = find(index, sub);
  if (!e) throw std::out_of_range(fmt::format("object 0x{:04X}:{:02X} is not in the dictionary", index, sub));
  if (!is_signed(e->type)) return static_cast<int32_t>(e->value);
  return canopen::sign_extend(e->value, 8 * size_of(e->type));
}

void ObjectDictionary::set(uint16_t index, uint8_t sub, uint32_t raw) {
  Entry* e = find(index, sub);
  if (!e) throw std::out_of_range(fmt::format("object 0x{:04X}:{:02X} is not in the dictionary", index, sub));
  e->value = mask_to(e->type, raw);
}

void ObjectDictionary::restore_defaults(uint16_t first, uint16_t last) {
  for (auto& [k, e] : entries_)
    if (e.index >= first && e.index <= last) e.value = e.default_value;
}

std::vector<const ObjectDictionary::Entry*> ObjectDictionary::entries() const {
  std::vector<const Entry*> out;
  out.reserve(entries_.size());
  for (const auto& [k, e] : entries_) out.push_back(&e);
  return out;
}

}  // namespace motor::drive
