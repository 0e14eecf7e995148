// IntakeServer, the message side: the path's life from PATH_BEGIN (or PATH_PIPE_BRIDE) through
// validation into the ring, START/STOP to the cycle, and RUN_END when the cycle says it is over.
#include <cmath>

#include "arcsym/firmware/intake_server.hpp"

namespace arcsym::firmware {

using namespace protocol;

namespace {

constexpr std::uint32_t kMaxTurns = 1000;
/// Generated samples per loop pass once running: ~2 ms of dry run, so the loop stays responsive.
constexpr std::uint32_t kGenerateBatch = 512;

bool is_running(ControllerState s) {
  return s == ControllerState::running || s == ControllerState::stopping;
}

}  // namespace

std::uint32_t IntakeServer::credit() const {
  if (kind_ != PathKind::samples || intake_ == IntakeState::rejected || input_done_) return 0;
  // The validator holds one sample back (its twist needs the next), which needs a slot too.
  const std::size_t free = ring_.free_slots();
  const std::size_t pending = received_ > validator_.validated() ? 1 : 0;
  std::size_t c = free > pending ? free - pending : 0;
  if (total_ > 0) c = std::min<std::size_t>(c, total_ - received_);
  return static_cast<std::uint32_t>(c);
}

bool IntakeServer::may_push() const {
  if (kind_ == PathKind::none || intake_ == IntakeState::rejected) return false;
  if (!run_active_) return true;
  // Once the run is over the cycle clears the ring: nothing more may go in.
  return !run_seen_running_ || read_status().state == ControllerState::running;
}

bool IntakeServer::push(const RingSample& s) {
  return may_push() && ring_.push(s);
}

void IntakeServer::drop_path() {
  kind_ = PathKind::none;
  intake_ = IntakeState::empty;
  owner_ = -1;
  total_ = received_ = generated_ = 0;
  input_done_ = false;
  have_held_ = false;
}

void IntakeServer::reject_path(std::uint32_t seq) {
  intake_ = IntakeState::rejected;
  have_held_ = false;
  if (run_active_) {  // streamed: stop now, long before the cycle reaches the bad sample
    stop_pending_ = true;
    post_pending_stop(read_status());
  }
  if (owner_ >= 0)
    send_error(clients_[static_cast<std::size_t>(owner_)], seq, ErrorCode::path_rejected,
               validator_.fault_index(), "%s", validator_.reason());
}

bool IntakeServer::handle(std::size_t i, const FrameHeader& h, const std::uint8_t* p) {
  Client& c = clients_[i];
  if (h.type == MsgType::hello) {
    on_hello(c, h, p);
    return true;
  }
  if (!c.hello) {
    send_error(c, h.sequence, ErrorCode::not_hello, kNoSample, "send HELLO first");
    return true;
  }
  switch (h.type) {
    case MsgType::path_begin:
      on_path_begin(i, h, p);
      return true;
    case MsgType::path_samples:
      return on_path_samples(i, h, p);
    case MsgType::path_arc:
      on_path_arc(i, h, p);
      return true;
    case MsgType::path_pipe_bride:
      on_pipe_bride(i, h, p);
      return true;
    case MsgType::path_end:
      return on_path_end(i, h, p);
    case MsgType::start:
      on_start(i, h, p);
      return true;
    case MsgType::stop:
      on_stop(c, h, p);
      return true;
    case MsgType::reset_fault:
      on_reset(c, h, p);
      return true;
    case MsgType::cell_req:
      on_cell_req(c, h, p);
      return true;
    case MsgType::status_req:
      if (h.length != 0) {
        send_error(c, h.sequence, ErrorCode::bad_payload, kNoSample, "STATUS_REQ has no payload");
      } else {
        send_status(c, MsgType::status, false);
      }
      return true;
    case MsgType::telemetry_subscribe: {
      std::uint32_t period = 0;
      if (!decode_u32(p, h.length, period) || (period != 0 && period < 10)) {
        send_error(c, h.sequence, ErrorCode::bad_payload, kNoSample,
                   "TELEMETRY_SUBSCRIBE: period 0 (off) or >= 10 ms");
        return true;
      }
      c.telemetry_ms = period;
      c.next_telemetry_ms = now_ms();
      send_ack(c, h.sequence);
      return true;
    }
    default:
      send_error(c, h.sequence, ErrorCode::unknown_type, kNoSample, "%s is not a request",
                 to_string(h.type));
      return true;
  }
}

void IntakeServer::on_hello(Client& c, const FrameHeader& h, const std::uint8_t* p) {
  Hello m;
  if (!decode(p, h.length, m)) {
    send_error(c, h.sequence, ErrorCode::bad_payload, kNoSample, "HELLO: bad payload");
    return;
  }
  if (m.version != kVersion) {
    send_error(c, h.sequence, ErrorCode::bad_version, kNoSample,
               "client speaks protocol version %u, server %u", m.version, kVersion);
    return;
  }
  c.hello = true;
  const std::size_t pn = encode(hello_ack_, payload_.data(), payload_.size());
  send(c, MsgType::hello_ack, payload_.data(), pn);
}

void IntakeServer::on_cell_req(Client& c, const FrameHeader& h, const std::uint8_t* p) {
  std::uint32_t offset = 0;
  const std::size_t total = cell_.text.size();
  if (!decode_u32(p, h.length, offset) || offset > total) {
    send_error(c, h.sequence, ErrorCode::bad_payload, kNoSample,
               "CELL_REQ: an offset into the cell text (0..%zu)", total);
    return;
  }
  CellText m;
  m.total = static_cast<std::uint32_t>(total);
  m.offset = offset;
  const std::size_t left = total - offset;
  m.count = static_cast<std::uint16_t>(left < kMaxCellChunk ? left : kMaxCellChunk);
  for (std::size_t k = 0; k < m.count; ++k) m.bytes[k] = cell_.text[offset + k];
  const std::size_t pn = encode(m, payload_.data(), payload_.size());
  send(c, MsgType::cell_text, payload_.data(), pn);
}

bool IntakeServer::begin_path(std::size_t i, const FrameHeader& h, PathKind kind,
                              std::uint32_t total) {
  Client& c = clients_[i];
  if (owner_ >= 0 && owner_ != static_cast<int>(i) && kind_ != PathKind::none) {
    send_error(c, h.sequence, ErrorCode::busy, kNoSample, "another client is loading a path");
    return false;
  }
  const ControllerStatus s = read_status();
  if (run_active_ || s.state != ControllerState::idle) {
    send_error(c, h.sequence, ErrorCode::not_idle, kNoSample, "controller is %s, not idle",
               run_active_ ? "running a path" : to_string(s.state));
    return false;
  }
  // Idle: the cycle does not pop, so dropping what a stopped run left behind is safe here.
  ring_.clear();
  drop_path();
  kind_ = kind;
  owner_ = static_cast<int>(i);
  total_ = total;
  intake_ = IntakeState::receiving;
  Vec7 current;
  for (int j = 0; j < 6; ++j) current(j) = s.theta[static_cast<std::size_t>(j)];
  current(6) = s.virtual_joint;
  validator_.begin(current);
  return true;
}

void IntakeServer::on_path_begin(std::size_t i, const FrameHeader& h, const std::uint8_t* p) {
  Client& c = clients_[i];
  PathBegin m;
  if (!decode(p, h.length, m)) {
    send_error(c, h.sequence, ErrorCode::bad_payload, kNoSample, "PATH_BEGIN: bad payload");
    return;
  }
  if (!(std::abs(m.period_s - dt_) <= 1e-9)) {
    send_error(c, h.sequence, ErrorCode::bad_period, kNoSample,
               "sample period %.6g s differs from the controller's cycle %.6g s", m.period_s, dt_);
    return;
  }
  if (!begin_path(i, h, PathKind::samples, m.total)) return;
  send_ack(c, h.sequence);
}

void IntakeServer::on_path_arc(std::size_t i, const FrameHeader& h, const std::uint8_t* p) {
  Client& c = clients_[i];
  if (owner_ != static_cast<int>(i) || kind_ != PathKind::samples || received_ > 0) {
    send_error(c, h.sequence, ErrorCode::protocol_order, kNoSample,
               "PATH_ARC belongs between PATH_BEGIN and the first PATH_SAMPLES");
    return;
  }
  PathArc m;
  if (!decode(p, h.length, m)) {
    send_error(c, h.sequence, ErrorCode::bad_payload, kNoSample, "PATH_ARC: bad payload");
    return;
  }
  char why[160];
  const ArcSegment& last = m.segments[m.count - 1U];
  if (total_ > 0 && last.end > total_) {
    send_error(c, h.sequence, ErrorCode::bad_payload, last.first,
               "PATH_ARC: the last arc segment ends at sample %u, beyond the path's %u", last.end,
               total_);
    return;
  }
  if (!validator_.set_arc_segments(m.segments.data(), m.count, why, sizeof why)) {
    send_error(c, h.sequence, ErrorCode::bad_payload, kNoSample, "PATH_ARC: %s", why);
    return;
  }
  send_ack(c, h.sequence);
}

bool IntakeServer::on_path_samples(std::size_t i, const FrameHeader& h, const std::uint8_t* p) {
  Client& c = clients_[i];
  if (owner_ != static_cast<int>(i) || kind_ != PathKind::samples) {
    send_error(c, h.sequence, ErrorCode::protocol_order, kNoSample,
               "PATH_SAMPLES without PATH_BEGIN");
    return true;
  }
  if (intake_ == IntakeState::rejected) {
    send_error(c, h.sequence, ErrorCode::path_rejected, validator_.fault_index(),
               "path already rejected: %s", validator_.reason());
    return true;
  }
  if (!decode(p, h.length, batch_)) {
    send_error(c, h.sequence, ErrorCode::bad_payload, kNoSample, "PATH_SAMPLES: bad payload");
    return true;
  }
  if (batch_.first != received_ || input_done_ ||
      (total_ > 0 && received_ + batch_.count > total_)) {
    send_error(c, h.sequence, ErrorCode::bad_payload, batch_.first,
               "PATH_SAMPLES: first index %u, expected %u of %u", batch_.first, received_, total_);
    return true;
  }
  if (ring_.free_slots() < batch_.count || !may_push()) {
    if (run_active_ && intake_ != IntakeState::rejected) return false;  // wait for the cycle
    send_error(c, h.sequence, ErrorCode::protocol_order, batch_.first,
               "%u samples beyond the credit of %u: send START to drain the ring", batch_.count,
               credit());
    return true;
  }
  RingSample rs;
  for (std::size_t k = 0; k < batch_.count; ++k) {
    const WireSample& w = batch_.samples[k];
    PartSample s;
    s.p = Vec3(w.p[0], w.p[1], w.p[2]);
    s.q = Vec3(w.q[0], w.q[1], w.q[2]);
    ++received_;
    // Room and may_push() were checked once for the whole batch above: a validated sample is
    // never dropped here (a status read that fails mid-batch, the cycle thread caught inside a
    // publish, used to read as "run over" and lose one sample, a jump the cycle then refused).
    if (validator_.push(s, rs)) ring_.push(rs);
    if (validator_.rejected()) {
      reject_path(h.sequence);
      return true;
    }
  }
  send_ack(c, h.sequence);
  return true;
}

bool IntakeServer::on_path_end(std::size_t i, const FrameHeader& h, const std::uint8_t* p) {
  Client& c = clients_[i];
  std::uint32_t sent = 0;
  if (!decode_u32(p, h.length, sent)) {
    send_error(c, h.sequence, ErrorCode::bad_payload, kNoSample, "PATH_END: bad payload");
    return true;
  }
  if (owner_ != static_cast<int>(i) || kind_ != PathKind::samples || input_done_ ||
      intake_ == IntakeState::rejected) {
    send_error(c, h.sequence, ErrorCode::protocol_order, kNoSample, "PATH_END without a path");
    return true;
  }
  if (sent != received_ || (total_ > 0 && sent != total_)) {
    send_error(c, h.sequence, ErrorCode::bad_payload, kNoSample,
               "PATH_END says %u samples, %u received of %u announced", sent, received_, total_);
    return true;
  }
  if (ring_.free_slots() == 0 || !may_push()) {
    if (run_active_) return false;  // wait for the cycle
    send_error(c, h.sequence, ErrorCode::protocol_order, kNoSample, "ring full: send START first");
    return true;
  }
  RingSample rs;
  if (validator_.finish(rs)) ring_.push(rs);  // room and may_push() checked above
  if (validator_.rejected()) {
    reject_path(h.sequence);
    return true;
  }
  input_done_ = true;
  if (!run_active_) intake_ = IntakeState::validated;
  send_ack(c, h.sequence);
  return true;
}

void IntakeServer::on_pipe_bride(std::size_t i, const FrameHeader& h, const std::uint8_t* p) {
  Client& c = clients_[i];
  PathPipeBride m;
  if (!decode(p, h.length, m)) {
    send_error(c, h.sequence, ErrorCode::bad_payload, kNoSample, "PATH_PIPE_BRIDE: bad payload");
    return;
  }
  const double steps = m.period_s / dt_;
  const double ramp_steps = m.ramp_s / dt_;
  const bool finite = std::isfinite(m.period_s) && std::isfinite(m.radius) &&
                      std::isfinite(m.beta) && std::isfinite(m.centre[0]) &&
                      std::isfinite(m.centre[1]) && std::isfinite(m.centre[2]) &&
                      std::isfinite(m.ramp_s);
  if (!finite || !(m.radius > 0.0) || m.turns < 1 || m.turns > kMaxTurns || !(steps >= 1.0) ||
      steps > 1e8 || std::abs(steps - std::round(steps)) > 1e-6 || !(m.ramp_s >= 0.0) ||
      m.ramp_s > 0.5 * m.turns * m.period_s ||
      std::abs(ramp_steps - std::round(ramp_steps)) > 1e-6) {
    send_error(c, h.sequence, ErrorCode::bad_payload, kNoSample,
               "PATH_PIPE_BRIDE: need finite values, radius > 0, 1..%u turns, and a period and "
               "ramp (<= half the run) that are whole numbers of %.6g s cycles",
               kMaxTurns, dt_);
    return;
  }
  // Ramps: one pass of turns * T + ramp_s seconds (arcsym::PipeBrideRun), sampled at k * dt
  // for k < duration / dt, as `weldpath simulate --ramp-s` samples it.
  const double count =
      m.ramp_s > 0.0 ? std::round(steps * m.turns + ramp_steps) : std::round(steps) * m.turns;
  if (count > 4e9) {
    send_error(c, h.sequence, ErrorCode::bad_payload, kNoSample,
               "PATH_PIPE_BRIDE: too many samples");
    return;
  }
  if (!begin_path(i, h, PathKind::pipe_bride, static_cast<std::uint32_t>(count))) return;
  pipe_.path.period_s = m.period_s;
  pipe_.path.radius_m = m.radius;
  pipe_.path.center = Vec3(m.centre[0], m.centre[1], m.centre[2]);
  pipe_.path.beta = m.beta;
  pipe_.turns = static_cast<int>(m.turns);
  pipe_.ramp_s = m.ramp_s;
  steps_ = static_cast<std::uint32_t>(std::round(steps));
  // Fill the ring now (bounded by its capacity): a path that fits is then validated whole
  // before this ACK, and a longer one is prefilled so START can follow at once.
  generate();
  if (intake_ == IntakeState::rejected) return;  // reject_path() answered
  send_ack(c, h.sequence);
}

void IntakeServer::generate() {
  if (kind_ != PathKind::pipe_bride || input_done_ || intake_ == IntakeState::rejected) return;
  const std::uint32_t batch = run_active_ ? kGenerateBatch : total_;
  for (std::uint32_t n = 0; n < batch && !input_done_; ++n) {
    if (!have_held_) {
      // The same sample times as weldpath's simulation: t = (k mod steps) * dt without ramps,
      // t = k * dt on the run from rest to rest with them.
      const PathSample s =
          pipe_.ramp_s > 0.0
              ? pipe_bride_run_sample(pipe_, static_cast<double>(generated_) * dt_)
              : pipe_bride_sample(pipe_.path, static_cast<double>(generated_ % steps_) * dt_);
      if (!validator_.push_complete(s, held_)) {
        reject_path(0);
        return;
      }
      held_.last = generated_ + 1 == total_;
      have_held_ = true;
    }
    if (!push(held_)) return;  // ring full: the cycle makes room
    have_held_ = false;
    ++generated_;
    if (generated_ == total_) {
      input_done_ = true;
      if (!run_active_) intake_ = IntakeState::validated;
    }
  }
}

void IntakeServer::on_start(std::size_t i, const FrameHeader& h, const std::uint8_t* p) {
  Client& c = clients_[i];
  Token t;
  if (!decode(p, h.length, t)) {
    send_error(c, h.sequence, ErrorCode::bad_payload, kNoSample, "START: bad payload");
    return;
  }
  if (owner_ != static_cast<int>(i) || kind_ == PathKind::none) {
    send_error(c, h.sequence, ErrorCode::no_path, kNoSample, "no path loaded by this client");
    return;
  }
  const ControllerStatus s = read_status();
  if (run_active_ || s.state != ControllerState::idle) {
    send_error(c, h.sequence, ErrorCode::not_idle, kNoSample, "controller is %s, not idle",
               run_active_ ? "running a path" : to_string(s.state));
    return;
  }
  // Whole path validated, or a long one whose validated part fills the ring.
  // (A sampled path's credit is zero when the ring is full but for the slot of the sample the
  // validator holds back.)
  const bool prefilled = validator_.validated() > 0 &&
                         (kind_ == PathKind::samples ? credit() == 0 : ring_.free_slots() == 0);
  if (intake_ == IntakeState::rejected ||
      (intake_ != IntakeState::validated && !(intake_ == IntakeState::receiving && prefilled))) {
    send_error(c, h.sequence, ErrorCode::no_path, kNoSample,
               "path not validated: %u samples validated%s%s", validator_.validated(),
               intake_ == IntakeState::rejected ? ", rejected: " : "",
               intake_ == IntakeState::rejected ? validator_.reason() : "");
    return;
  }
  CommandRequest r;
  r.command = Command::start;
  r.path_length = total_;
  r.token = next_token_++;
  r.start_theta = validator_.start_theta();
  if (!mailbox_.post(r)) {
    send_error(c, h.sequence, ErrorCode::command_refused, kNoSample,
               "the cycle has not taken the previous command yet");
    return;
  }
  run_active_ = true;
  run_seen_running_ = false;
  run_client_ = static_cast<int>(i);
  run_token_ = r.token;
  client_token_ = t.token;
  if (intake_ == IntakeState::receiving) intake_ = IntakeState::streaming;
  send_ack(c, h.sequence);
}

void IntakeServer::on_stop(Client& c, const FrameHeader& h, const std::uint8_t* p) {
  Token t;
  if (!decode(p, h.length, t)) {
    send_error(c, h.sequence, ErrorCode::bad_payload, kNoSample, "STOP: bad payload");
    return;
  }
  // Any client may stop the robot. Posted as soon as the mailbox is free.
  stop_pending_ = true;
  watch_run();
  send_ack(c, h.sequence);
}

void IntakeServer::on_reset(Client& c, const FrameHeader& h, const std::uint8_t* p) {
  Token t;
  if (!decode(p, h.length, t)) {
    send_error(c, h.sequence, ErrorCode::bad_payload, kNoSample, "RESET_FAULT: bad payload");
    return;
  }
  // The cycle cannot clear a fault: after a quick stop the drives are left in Fault or Quick
  // Stop Active, a lost node may need NMT start, and only bring-up walks them back through the
  // CiA 402 sequence. So the request is refused, always, and says what does clear it.
  const bool in_fault = read_status().state == ControllerState::fault;
  send_error(c, h.sequence, ErrorCode::command_refused, kNoSample,
             in_fault ? "RESET_FAULT is not supported: restart weldctl to clear the fault (its "
                        "bring-up re-enables the drives)"
                      : "RESET_FAULT is not supported (and the controller is not in fault); a "
                        "fault is cleared by restarting weldctl");
}

void IntakeServer::post_pending_stop(const ControllerStatus& s) {
  if (!stop_pending_) return;
  if (!is_running(s.state) && !run_active_) {
    stop_pending_ = false;  // nothing to stop
    return;
  }
  CommandRequest r;
  r.command = Command::stop;
  r.token = next_token_++;
  r.reason = stop_reason_;
  if (mailbox_.post(r)) {
    stop_pending_ = false;
    stop_reason_ = StopReason::operator_stop;
  }  // else: the mailbox is busy, retry next pass
}

void IntakeServer::watch_run() {
  const ControllerStatus s = read_status();
  post_pending_stop(s);
  if (!run_active_) return;
  if (is_running(s.state)) run_seen_running_ = true;
  // The cycle took START (tokens increase) and the run is over: it ran and came to rest, or
  // it stopped between two looks of ours, leaving its stop reason.
  const bool taken = static_cast<std::int32_t>(s.last_token - run_token_) >= 0;
  const bool at_rest = s.state == ControllerState::idle || s.state == ControllerState::fault;
  if (!(taken && at_rest && (run_seen_running_ || s.last_stop != StopReason::none))) return;
  run_active_ = false;
  stop_pending_ = false;
  if (run_client_ >= 0)
    send_status(clients_[static_cast<std::size_t>(run_client_)], MsgType::run_end, false);
  run_client_ = -1;
  drop_path();
}

}  // namespace arcsym::firmware
