#include "arcsym/hal/bus/inproc_bus.hpp"

namespace arcsym::hal {

InprocBus::InprocBus() {
  for (auto& e : endpoints_) e.bus_ = this;
}

void InprocBus::broadcast(const InprocEndpoint* from, const canopen::Frame& f) {
  log_[total_ % kLogDepth] = f;
  ++total_;
  if (log_count_ < kLogDepth) ++log_count_;
  for (auto& e : endpoints_) {
    if (&e == from) continue;
    if (!e.push(f)) ++e.counters_.rx_dropped;
  }
}

bool InprocEndpoint::push(const canopen::Frame& f) {
  if (count_ == kDepth) return false;
  ring_[(head_ + count_) % kDepth] = f;
  ++count_;
  return true;
}

TxResult InprocEndpoint::send(const canopen::Frame& f) {
  if (refuse_ > 0) {
    --refuse_;
    ++counters_.unsent;
    return TxResult::WouldBlock;
  }
  bus_->broadcast(this, f);
  ++counters_.sent;
  return TxResult::Sent;
}

RxResult InprocEndpoint::receive(canopen::Frame& f) {
  if (count_ == 0) return RxResult::Empty;
  f = ring_[head_];
  head_ = (head_ + 1) % kDepth;
  --count_;
  ++counters_.received;
  if (f.can_id & CAN_ERR_FLAG) ++counters_.error_frames;
  return RxResult::Frame;
}

}  // namespace arcsym::hal
