#include "robots/motor/drive/eds.hpp"

#include <fmt/format.h>

#include <map>
#include <vector>

#include "robots/motor/canopen/pdo.hpp"

namespace motor::drive {
namespace {

const char* eds_type(DataType t) {
  switch (t) {
    case DataType::I8: return "0x0002";
    case DataType::I16: return "0x0003";
    case DataType::I32: return "0x0004";
    case DataType::U8: return "0x0005";
    case DataType::U16: return "0x0006";
    case DataType::U32: return "0x0007";
  }
  return "0x0007";
}

const char* eds_access(Access a) {
  switch (a) {
    case Access::RO: return "ro";
    case Access::WO: return "wo";
    case Access::RW: return "rw";
    case Access::Const: return "const";
  }
  return "rw";
}

std::string default_value(const ObjectDictionary::Entry& e) {
  switch (e.type) {
    case DataType::I8: return fmt::format("{}", static_cast<int8_t>(e.default_value));
    case DataType::I16: return fmt::format("{}", static_cast<int16_t>(e.default_value));
    case DataType::I32: return fmt::format("{}", static_cast<int32_t>(e.default_value));
    default: return fmt::format("0x{:X}", e.default_value);
  }
}

// COB-IDs that follow the node id are written as $NODEID+base so one EDS serves every node.
bool node_relative(const ObjectDictionary::Entry& e) {
  return (e.index == 0x1014 && e.sub == 0) ||
         (e.sub == 1 && ((e.index >= 0x1400 && e.index <= 0x1403) || (e.index >= 0x1800 && e.index <= 0x1803)));
}

void variable(std::string& out, const std::string& section, const ObjectDictionary::Entry& e, uint8_t node) {
  const std::string def =
      node_relative(e) ? fmt::format("$NODEID+0x{:X}", e.default_value - node) : default_value(e);
  out += fmt::format("[{}]\nParameterName={}\nObjectType=0x7\nDataType={}\nAccessType={}\nDefaultValue={}\nPDOMapping={}\n\n",
                     section, e.name, eds_type(e.type), eds_access(e.access), def, e.mappable ? 1 : 0);
}

}  // namespace

std::string to_eds(const ObjectDictionary& od, const DriveConfig& config) {
  std::map<uint16_t, std::vector<const ObjectDictionary::Entry*>> objects;
  for (const auto* e : od.entries()) objects[e->index].push_back(e);

  std::vector<uint16_t> mandatory, optional, manufacturer;
  for (const auto& [index, subs] : objects) {
    if (index == 0x1000 || index == 0x1001 || index == 0x1018) mandatory.push_back(index);
    else if (index >= 0x2000 && index < 0x6000) manufacturer.push_back(index);
    else optional.push_back(index);
  }
  std::string out;
  out += fmt::format("[FileInfo]\nFileName=cia402_drive.eds\nFileVersion=1\nFileRevision=0\nEDSVersion=4.0\n"
                     "Description=Robot cleaning CiA 402 drive: {}\nCreatedBy=robots/motor/drive\n\n",
                     config.name);
  out += fmt::format("[DeviceInfo]\nVendorName=robot cleaning\nVendorNumber=0x{:X}\nProductName={}\nProductNumber=0x{:X}\n"
                     "RevisionNumber=0x{:X}\nBaudRate_125=1\nBaudRate_250=1\nBaudRate_500=1\nBaudRate_1000=1\n"
                     "SimpleBootUpMaster=0\nSimpleBootUpSlave=1\nGranularity=8\nDynamicChannelsSupported=0\n"
                     "GroupMessaging=0\nNrOfRXPDO=4\nNrOfTXPDO=4\nLSS_Supported=0\n\n",
                     config.vendor_id, config.name, config.product_code, config.revision);
  auto list = [&](const char* name, const std::vector<uint16_t>& v) {
    out += fmt::format("[{}]\nSupportedObjects={}\n", name, v.size());
    for (size_t i = 0; i < v.size(); ++i) out += fmt::format("{}=0x{:04X}\n", i + 1, v[i]);
    out += "\n";
  };
  auto body = [&](const std::vector<uint16_t>& v) {
    for (uint16_t index : v) {
      const auto& subs = objects[index];
      if (subs.size() == 1 && subs[0]->sub == 0) {
        variable(out, fmt::format("{:04X}", index), *subs[0], config.node_id);
        continue;
      }
      // A record: its name is the object's, taken from the PDO/heartbeat area conventions.
      std::string name = fmt::format("object 0x{:04X}", index);
      if (index >= 0x1400 && index < 0x1600) name = fmt::format("RPDO{} communication parameter", index - 0x1400 + 1);
      else if (index >= 0x1600 && index < 0x1800) name = fmt::format("RPDO{} mapping parameter", index - 0x1600 + 1);
      else if (index >= 0x1800 && index < 0x1A00) name = fmt::format("TPDO{} communication parameter", index - 0x1800 + 1);
      else if (index >= 0x1A00 && index < 0x1C00) name = fmt::format("TPDO{} mapping parameter", index - 0x1A00 + 1);
      else if (index == 0x1016) name = "consumer heartbeat time";
      else if (index == 0x1018) name = "identity object";
      else if (index == 0x1029) name = "error behaviour";
      out += fmt::format("[{:04X}]\nParameterName={}\nObjectType=0x9\nSubNumber={}\n\n", index, name, subs.size());
      for (const auto* e : subs) variable(out, fmt::format("{:04X}sub{:X}", index, e->sub), *e, config.node_id);
    }
  };
  list("MandatoryObjects", mandatory);
  body(mandatory);
  list("OptionalObjects", optional);
  body(optional);
  list("ManufacturerObjects", manufacturer);
  body(manufacturer);
  return out;
}

}  // namespace motor::drive
