#include "pal/can/udpmc_codec.hpp"

#include <array>
#include <bit>
#include <cstring>
#include <string_view>

#include <fmt/format.h>

namespace pal::can::udpmc {
namespace {

void put_be(std::vector<uint8_t>& out, uint64_t v, int bytes) {
  for (int i = bytes - 1; i >= 0; --i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
}

void put_str(std::vector<uint8_t>& out, std::string_view s) {  // keys only, all < 32 bytes
  out.push_back(static_cast<uint8_t>(0xa0 | s.size()));
  out.insert(out.end(), s.begin(), s.end());
}

void put_bool(std::vector<uint8_t>& out, bool b) { out.push_back(b ? 0xc3 : 0xc2); }

// msgpack-python picks the shortest encoding of a non-negative int.
void put_uint(std::vector<uint8_t>& out, uint64_t v) {
  if (v < 0x80) {
    out.push_back(static_cast<uint8_t>(v));
  } else if (v <= 0xff) {
    out.push_back(0xcc);
    put_be(out, v, 1);
  } else if (v <= 0xffff) {
    out.push_back(0xcd);
    put_be(out, v, 2);
  } else if (v <= 0xffffffffULL) {
    out.push_back(0xce);
    put_be(out, v, 4);
  } else {
    out.push_back(0xcf);
    put_be(out, v, 8);
  }
}

// A parsed msgpack value; arrays are kept only as their raw extent (data may be a list of ints).
struct Value {
  enum class Type { nil, boolean, uint, sint, real, str, bin, array, map, ext };
  Type type = Type::nil;
  bool b = false;
  uint64_t u = 0;
  int64_t i = 0;
  double d = 0;
  std::span<const uint8_t> bytes;  // str/bin payload
  std::vector<Value> items;        // array elements
  size_t count = 0;                // map entries (top level only)
};

class Reader {
 public:
  explicit Reader(std::span<const uint8_t> in) : in_(in) {}
  size_t pos() const { return pos_; }
  bool at_end() const { return pos_ == in_.size(); }

  // Parses one value; nested maps are parsed and discarded (depth-limited). Returns false with
  // error_ set on truncation, reserved bytes or excess nesting.
  bool value(Value& v, int depth = 0) {
    if (depth > 8) return err("nesting deeper than 8 levels");
    uint8_t t = 0;
    if (!byte(t)) return false;
    if (t <= 0x7f) return set_uint(v, t);
    if (t >= 0xe0) { v.type = Value::Type::sint; v.i = static_cast<int8_t>(t); return true; }
    if ((t & 0xf0) == 0x80) return map_body(v, t & 0x0f, depth);
    if ((t & 0xf0) == 0x90) return array_body(v, t & 0x0f, depth);
    if ((t & 0xe0) == 0xa0) return raw(v, Value::Type::str, t & 0x1f);
    uint64_t n = 0;
    switch (t) {
      case 0xc0: v.type = Value::Type::nil; return true;
      case 0xc2: case 0xc3: v.type = Value::Type::boolean; v.b = t == 0xc3; return true;
      case 0xc4: return be(n, 1) && raw(v, Value::Type::bin, n);
      case 0xc5: return be(n, 2) && raw(v, Value::Type::bin, n);
      case 0xc6: return be(n, 4) && raw(v, Value::Type::bin, n);
      case 0xc7: return be(n, 1) && ext(v, n);
      case 0xc8: return be(n, 2) && ext(v, n);
      case 0xc9: return be(n, 4) && ext(v, n);
      case 0xca: {
        if (!be(n, 4)) return false;
        v.type = Value::Type::real;
        v.d = std::bit_cast<float>(static_cast<uint32_t>(n));
        return true;
      }
      case 0xcb: {
        if (!be(n, 8)) return false;
        v.type = Value::Type::real;
        v.d = std::bit_cast<double>(n);
        return true;
      }
      case 0xcc: return be(n, 1) && set_uint(v, n);
      case 0xcd: return be(n, 2) && set_uint(v, n);
      case 0xce: return be(n, 4) && set_uint(v, n);
      case 0xcf: return be(n, 8) && set_uint(v, n);
      case 0xd0: return be(n, 1) && set_sint(v, static_cast<int8_t>(n));
      case 0xd1: return be(n, 2) && set_sint(v, static_cast<int16_t>(n));
      case 0xd2: return be(n, 4) && set_sint(v, static_cast<int32_t>(n));
      case 0xd3: return be(n, 8) && set_sint(v, static_cast<int64_t>(n));
      case 0xd4: return ext(v, 1);
      case 0xd5: return ext(v, 2);
      case 0xd6: return ext(v, 4);
      case 0xd7: return ext(v, 8);
      case 0xd8: return ext(v, 16);
      case 0xd9: return be(n, 1) && raw(v, Value::Type::str, n);
      case 0xda: return be(n, 2) && raw(v, Value::Type::str, n);
      case 0xdb: return be(n, 4) && raw(v, Value::Type::str, n);
      case 0xdc: return be(n, 2) && array_body(v, n, depth);
      case 0xdd: return be(n, 4) && array_body(v, n, depth);
      case 0xde: return be(n, 2) && map_body(v, n, depth);
      case 0xdf: return be(n, 4) && map_body(v, n, depth);
      default: return err(fmt::format("reserved msgpack byte 0x{:02x} at offset {}", t, pos_ - 1));
    }
  }

  // Map header only (for the top level, whose entries the caller reads).
  bool map_header(size_t& n) {
    uint8_t t = 0;
    if (!byte(t)) return false;
    uint64_t m = 0;
    if ((t & 0xf0) == 0x80) m = t & 0x0f;
    else if (t == 0xde) { if (!be(m, 2)) return false; }
    else if (t == 0xdf) { if (!be(m, 4)) return false; }
    else return err(fmt::format("top-level value is not a map (type byte 0x{:02x})", t));
    n = m;
    return true;
  }

  const std::string& error() const { return error_; }
  bool err(std::string e) { if (error_.empty()) error_ = std::move(e); return false; }

 private:
  bool byte(uint8_t& b) {
    if (pos_ >= in_.size()) return err(fmt::format("truncated at offset {}", pos_));
    b = in_[pos_++];
    return true;
  }
  bool be(uint64_t& v, int bytes) {
    if (in_.size() - pos_ < static_cast<size_t>(bytes)) return err(fmt::format("truncated at offset {}", pos_));
    v = 0;
    for (int k = 0; k < bytes; ++k) v = v << 8 | in_[pos_++];
    return true;
  }
  bool raw(Value& v, Value::Type type, uint64_t n) {
    if (in_.size() - pos_ < n) return err(fmt::format("string/bin of {} bytes truncated at offset {}", n, pos_));
    v.type = type;
    v.bytes = in_.subspan(pos_, n);
    pos_ += n;
    return true;
  }
  bool ext(Value& v, uint64_t n) {
    uint64_t type = 0;
    if (!be(type, 1)) return false;
    if (!raw(v, Value::Type::ext, n)) return false;
    v.type = Value::Type::ext;
    return true;
  }
  bool array_body(Value& v, uint64_t n, int depth) {
    if (n > in_.size() - pos_) return err(fmt::format("array of {} items cannot fit in the datagram", n));
    v.type = Value::Type::array;
    v.items.resize(n);
    for (auto& item : v.items)
      if (!value(item, depth + 1)) return false;
    return true;
  }
  bool map_body(Value& v, uint64_t n, int depth) {
    if (n > in_.size() - pos_) return err(fmt::format("map of {} entries cannot fit in the datagram", n));
    v.type = Value::Type::map;
    v.count = n;
    for (uint64_t k = 0; k < 2 * n; ++k) {
      Value skip;
      if (!value(skip, depth + 1)) return false;
    }
    return true;
  }
  static bool set_uint(Value& v, uint64_t u) { v.type = Value::Type::uint; v.u = u; return true; }
  static bool set_sint(Value& v, int64_t i) {
    if (i >= 0) return set_uint(v, static_cast<uint64_t>(i));
    v.type = Value::Type::sint;
    v.i = i;
    return true;
  }

  std::span<const uint8_t> in_;
  size_t pos_ = 0;
  std::string error_;
};

Decoded malformed(std::string why) {
  Decoded d;
  d.status = Decoded::Status::malformed;
  d.error = std::move(why);
  return d;
}

// Flags: python-can tests truthiness; we accept only what a python-can sender can produce
// for a bool (True/False) plus nil and 0/1 from hand-written peers.
bool as_flag(const Value& v, bool& out) {
  switch (v.type) {
    case Value::Type::boolean: out = v.b; return true;
    case Value::Type::nil: out = false; return true;
    case Value::Type::uint: if (v.u > 1) return false; out = v.u == 1; return true;
    default: return false;
  }
}

}  // namespace

void encode(const Frame& f, std::vector<uint8_t>& out) {
  const uint8_t dlc = f.dlc;
  out.push_back(0x8b);  // fixmap, 11 entries, in pack_message()'s order
  put_str(out, "timestamp");
  out.push_back(0xcb);
  put_be(out, std::bit_cast<uint64_t>(f.timestamp), 8);
  put_str(out, "arbitration_id");
  put_uint(out, f.id);
  put_str(out, "is_extended_id");
  put_bool(out, f.extended);
  put_str(out, "is_remote_frame");
  put_bool(out, f.remote);
  put_str(out, "is_error_frame");
  put_bool(out, f.error);
  put_str(out, "channel");
  out.push_back(0xc0);
  put_str(out, "dlc");
  put_uint(out, dlc);
  put_str(out, "data");
  // can.Message drops the data of remote frames, so python-can sends an empty bin for them.
  const size_t n = f.remote ? 0 : std::min<size_t>(dlc, 8);
  out.push_back(0xc4);
  out.push_back(static_cast<uint8_t>(n));
  out.insert(out.end(), f.data.begin(), f.data.begin() + static_cast<std::ptrdiff_t>(n));
  put_str(out, "is_fd");
  put_bool(out, false);
  put_str(out, "bitrate_switch");
  put_bool(out, false);
  put_str(out, "error_state_indicator");
  put_bool(out, false);
}

std::vector<uint8_t> encode(const Frame& f) {
  std::vector<uint8_t> out;
  out.reserve(192);
  encode(f, out);
  return out;
}

Decoded decode(std::span<const uint8_t> datagram) {
  Reader r(datagram);
  size_t entries = 0;
  if (!r.map_header(entries)) return malformed(r.error());

  // can.Message's defaults for absent keys.
  uint64_t id = 0;
  bool extended = true, remote = false, error = false, fd = false, brs = false, esi = false;
  bool dlc_given = false;  // absent or nil: the data's length (can.Message's rule)
  uint64_t dlc = 0;
  std::vector<uint8_t> data;
  for (size_t e = 0; e < entries; ++e) {
    Value key, v;
    if (!r.value(key)) return malformed(r.error());
    if (key.type != Value::Type::str) return malformed(fmt::format("map key {} is not a string", e));
    const std::string_view k(reinterpret_cast<const char*>(key.bytes.data()), key.bytes.size());
    if (!r.value(v)) return malformed(r.error());
    if (k == "timestamp" || k == "channel" || k == "is_rx") continue;  // replaced / unused
    bool ok = true;
    if (k == "arbitration_id") {
      ok = v.type == Value::Type::uint;
      id = v.u;
      if (v.type == Value::Type::sint) return malformed("arbitration_id is negative");
    } else if (k == "is_extended_id") ok = as_flag(v, extended);
    else if (k == "is_remote_frame") ok = as_flag(v, remote);
    else if (k == "is_error_frame") ok = as_flag(v, error);
    else if (k == "is_fd") ok = as_flag(v, fd);
    else if (k == "bitrate_switch") ok = as_flag(v, brs);
    else if (k == "error_state_indicator") ok = as_flag(v, esi);
    else if (k == "dlc") {
      if (v.type == Value::Type::nil) dlc_given = false;
      else if (v.type == Value::Type::uint) { dlc_given = true; dlc = v.u; }
      else if (v.type == Value::Type::sint) return malformed("dlc is negative");
      else ok = false;
    } else if (k == "data") {
      data.clear();
      if (v.type == Value::Type::bin) data.assign(v.bytes.begin(), v.bytes.end());
      else if (v.type == Value::Type::array) {
        for (const Value& item : v.items) {
          if (item.type != Value::Type::uint || item.u > 255) return malformed("data list holds a non-byte value");
          data.push_back(static_cast<uint8_t>(item.u));
        }
      } else if (v.type != Value::Type::nil) ok = false;
    } else {
      return malformed(fmt::format("unknown key '{}'", k));
    }
    if (!ok) return malformed(fmt::format("key '{}' has the wrong type", k));
  }
  if (!r.at_end()) return malformed(fmt::format("{} extra bytes after the map", datagram.size() - r.pos()));

  // can.Message(check=True)'s rules (message.py, _check()).
  if (remote) data.clear();
  const uint64_t n = dlc_given ? dlc : data.size();
  if (remote && error) return malformed("both a remote and an error frame");
  if (remote && fd) return malformed("CAN FD does not support remote frames");
  if (extended ? id >= 0x20000000ULL : id >= 0x800) return malformed(fmt::format("arbitration_id 0x{:X} out of range", id));
  if (n > (fd ? 64u : 8u)) return malformed(fmt::format("dlc {} too large", n));
  if (!remote && n != data.size()) return malformed(fmt::format("dlc {} but {} data bytes", n, data.size()));
  if (!fd && (brs || esi)) return malformed("bitrate_switch/error_state_indicator set on a classic frame");

  Decoded d;
  if (fd) {
    d.status = Decoded::Status::fd_frame;
    return d;
  }
  d.status = Decoded::Status::ok;
  d.frame.id = static_cast<uint32_t>(id);
  d.frame.extended = extended;
  d.frame.remote = remote;
  d.frame.error = error;
  d.frame.dlc = static_cast<uint8_t>(n);
  std::copy(data.begin(), data.end(), d.frame.data.begin());
  return d;
}

}  // namespace pal::can::udpmc
