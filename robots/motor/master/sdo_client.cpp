#include "robots/motor/master/sdo_client.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "robots/motor/canopen/sdo.hpp"

namespace motor::master {

std::string SdoTransfer::describe() const {
  if (upload) return fmt::format("read 0x{:04X}:{:02X}", index, sub);
  return fmt::format("write 0x{:04X}:{:02X} = 0x{:X}", index, sub, value);
}

SdoClient::SdoClient(canopen::NodeId server, Send send, Time timeout, int retries)
    : server_(server), send_(std::move(send)), timeout_(timeout), retries_(retries) {}

void SdoClient::start(const SdoTransfer& t, Time now) {
  if (active_) throw std::logic_error(fmt::format("SDO client of node {}: {} while busy", server_, t.describe()));
  active_ = t;
  attempts_ = 0;
  transmit(now);
}

void SdoClient::transmit(Time now) {
  const SdoTransfer& t = *active_;
  send_(t.upload ? canopen::encode_sdo_upload_request(server_, t.index, t.sub)
                 : canopen::encode_sdo_download_request(server_, t.index, t.sub, t.value, t.size));
  ++attempts_;
  deadline_ = now + timeout_;
}

std::optional<SdoOutcome> SdoClient::on_response(const pal::can::Frame& f) {
  using Kind = canopen::SdoMessage::Kind;
  auto m = canopen::decode_sdo_response(f);
  if (!m || !active_ || m->index != active_->index || m->sub != active_->sub) {
    ++stale_;  // malformed, unexpected, or the answer to an earlier attempt's object
    return std::nullopt;
  }
  const SdoTransfer t = *active_;
  SdoOutcome out;
  if (m->kind == Kind::Abort) {
    out.abort_code = m->abort_code;
    out.error = fmt::format("SDO {} on node {} aborted: 0x{:08X} {}", t.describe(), server_, m->abort_code,
                            canopen::sdo_abort_text(m->abort_code));
  } else if (t.upload && m->kind == Kind::UploadData) {
    out.ok = true;
    out.value = m->value();
  } else if (!t.upload && m->kind == Kind::DownloadAck) {
    out.ok = true;
  } else {
    // A segmented upload or a wrong kind of answer: we only do expedited transfers.
    const auto abort = canopen::code(canopen::SdoAbort::CommandSpecifier);
    send_(canopen::encode_sdo_abort(canopen::cob::sdo_request(server_), t.index, t.sub, abort));
    out.abort_code = abort;
    out.error = fmt::format("SDO {} on node {}: unexpected response command 0x{:02X}", t.describe(), server_,
                            m->command);
  }
  active_.reset();
  return out;
}

std::optional<SdoOutcome> SdoClient::update(Time now) {
  if (!active_ || now < deadline_) return std::nullopt;
  if (attempts_ <= retries_) {
    transmit(now);
    return std::nullopt;
  }
  ++timeouts_;
  const SdoTransfer t = *active_;
  const auto abort = canopen::code(canopen::SdoAbort::Timeout);
  send_(canopen::encode_sdo_abort(canopen::cob::sdo_request(server_), t.index, t.sub, abort));
  active_.reset();
  SdoOutcome out;
  out.abort_code = abort;
  out.error = fmt::format("SDO {} on node {}: no answer after {} attempts", t.describe(), server_, attempts_);
  return out;
}

}  // namespace motor::master
