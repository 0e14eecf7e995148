/// \file
/// IntakeServer: weldctl's path intake, a TCP server speaking the protocol of protocol.hpp, run on
/// its own non-real-time thread. It validates every path with PathValidator before a sample of
/// it enters the ring, posts START/STOP/RESET to the cycle through the CommandMailbox, and
/// answers STATUS/TELEMETRY/RUN_END from the StatusBoard (which also gives it the current
/// joints a path is validated from).
///
/// After construction it does not allocate: fixed client slots, fixed buffers, poll() on at most
/// kMaxClients + 1 descriptors, IPv4 only (inet_pton; no getaddrinfo, the binary is static).
/// Bad input of any kind is answered with ERROR; it never stops the server.
///
/// Contract with the cycle (WeldController): the cycle pops the ring only while running, takes
/// START only from idle (setting last_token, state running and last_stop none in one status),
/// and clears the ring when a stop comes to rest. The intake pushes only samples of the path it
/// is loading or running, and clears the ring itself when a new path begins while idle, so
/// samples left by a stopped run can never start the next one.
///
/// Usage in weldctl's main (start-up may allocate; make the object static or allocate it then,
/// it is ~120 KB):
///   static IntakeServer intake(config, ring, mailbox, board);
///   char err[160];
///   if (!intake.listen(err, sizeof err)) { report err; exit }
///   std::thread t([&] { intake.run(quit); });   // returns once quit is true (<= 20 ms)
/// Construction and listen() are set-up; serving never allocates, and nothing throws.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "arcsym/firmware/command_mailbox.hpp"
#include "arcsym/firmware/controller_status.hpp"
#include "arcsym/firmware/path_ring.hpp"
#include "arcsym/firmware/path_validator.hpp"
#include "arcsym/firmware/protocol_messages.hpp"
#include "arcsym/firmware/weldctl_config.hpp"
#include "arcsym/pipe_bride.hpp"

namespace arcsym::firmware {

/// The path intake: a TCP server (non-blocking sockets, poll) on its own non-real-time thread that
/// validates paths with PathValidator and feeds the cycle through the path ring and the command
/// mailbox. All buffers are fixed at construction: serving never allocates; errors go to clients as
/// protocol errors, never as exceptions.
class IntakeServer {
 public:
  static constexpr std::size_t kMaxClients = 4;  ///< clients served at once
  static constexpr int kPollMs = 10;  ///< loop period when idle: telemetry and status watching

  /// An intake feeding `ring` and `mailbox` and reading `status`, all of which must outlive it;
  /// copies what it needs of config.
  IntakeServer(const WeldctlConfig& config, WeldPathRing& ring, CommandMailbox& mailbox,
               const StatusBoard& status);
  ~IntakeServer();
  IntakeServer(const IntakeServer&) = delete;
  IntakeServer& operator=(const IntakeServer&) = delete;

  /// Binds and listens on config.listen_address:listen_port (port 0: an ephemeral port, see
  /// port()). False with a one-line reason in `error` when that fails.
  bool listen(char* error, std::size_t n);
  /// The port actually bound (after listen()).
  std::uint16_t port() const { return port_; }

  /// Serves until `quit` becomes true. Call after a successful listen().
  void run(const std::atomic<bool>& quit);
  /// One iteration of run(): waits at most timeout_ms for sockets, then does due work.
  void poll_once(int timeout_ms);

 private:
  struct Client {
    int fd = -1;
    bool hello = false;
    bool seq_known = false;
    bool deferred = false;  ///< a PATH_SAMPLES frame waits for ring space (flow control)
    std::uint32_t expect_seq = 0;
    std::uint32_t out_seq = 0;
    std::uint32_t telemetry_ms = 0;  ///< 0: not subscribed
    std::int64_t next_telemetry_ms = 0;
    std::size_t rx_len = 0;
    std::size_t tx_len = 0;
    std::array<std::uint8_t, 2 * protocol::kMaxFrame> rx{};
    std::array<std::uint8_t, 16384> tx{};
  };

  enum class PathKind : std::uint8_t { none, samples, pipe_bride };

  // Sockets (intake_server.cpp).
  void accept_clients();
  void read_client(std::size_t i);
  void flush_client(Client& c);
  void close_client(std::size_t i);
  void process_rx(std::size_t i);
  bool send(Client& c, protocol::MsgType type, const std::uint8_t* payload, std::size_t n,
            bool droppable = false);
  void send_error(Client& c, std::uint32_t seq, protocol::ErrorCode code, std::uint32_t sample,
                  const char* fmt, ...) __attribute__((format(printf, 6, 7)));
  void send_ack(Client& c, std::uint32_t seq);
  void send_status(Client& c, protocol::MsgType type, bool droppable);

  // Messages and the path (intake_server_path.cpp). handle() returns false to defer the frame.
  bool handle(std::size_t i, const protocol::FrameHeader& h, const std::uint8_t* payload);
  void on_hello(Client& c, const protocol::FrameHeader& h, const std::uint8_t* p);
  void on_path_begin(std::size_t i, const protocol::FrameHeader& h, const std::uint8_t* p);
  bool on_path_samples(std::size_t i, const protocol::FrameHeader& h, const std::uint8_t* p);
  void on_pipe_bride(std::size_t i, const protocol::FrameHeader& h, const std::uint8_t* p);
  bool on_path_end(std::size_t i, const protocol::FrameHeader& h, const std::uint8_t* p);
  void on_start(std::size_t i, const protocol::FrameHeader& h, const std::uint8_t* p);
  void on_stop(Client& c, const protocol::FrameHeader& h, const std::uint8_t* p);
  void on_reset(Client& c, const protocol::FrameHeader& h, const std::uint8_t* p);
  bool begin_path(std::size_t i, const protocol::FrameHeader& h, PathKind kind,
                  std::uint32_t total);
  void reject_path(std::uint32_t seq);
  void generate();
  void watch_run();
  void post_pending_stop(const ControllerStatus& s);
  void drop_path();
  bool push(const RingSample& s);
  bool may_push() const;
  std::uint32_t credit() const;
  ControllerStatus read_status() const;
  protocol::StatusMessage status_message() const;
  static std::int64_t now_ms();

  // Configuration copied at construction (the config's strings are not read after it).
  std::array<char, 64> address_{};
  std::uint16_t config_port_ = 0;
  double dt_;
  protocol::HelloAck hello_ack_;

  WeldPathRing& ring_;
  CommandMailbox& mailbox_;
  const StatusBoard& board_;
  PathValidator validator_;

  int listen_fd_ = -1;
  std::uint16_t port_ = 0;
  std::array<Client, kMaxClients> clients_{};

  // The path being loaded or run.
  PathKind kind_ = PathKind::none;
  protocol::IntakeState intake_ = protocol::IntakeState::empty;
  int owner_ = -1;               ///< client slot that loads the path (-1: none)
  std::uint32_t total_ = 0;      ///< samples announced (0: streamed until PATH_END)
  std::uint32_t received_ = 0;   ///< samples received (samples path)
  bool input_done_ = false;      ///< PATH_END seen, or the generator finished
  PipeBrideRun pipe_;            ///< generated path (pipe_bride); ramp_s 0: no ramps
  std::uint32_t steps_ = 0;      ///< generator: samples per turn
  std::uint32_t generated_ = 0;  ///< generator: samples produced
  RingSample held_{};            ///< a validated sample waiting for ring space
  bool have_held_ = false;

  // The run.
  bool run_active_ = false;
  bool run_seen_running_ = false;
  bool stop_pending_ = false;  ///< a STOP to post as soon as the mailbox is free
  StopReason stop_reason_ = StopReason::operator_stop;  ///< its reason (host_lost: client gone)
  int run_client_ = -1;
  std::uint32_t run_token_ = 0;     ///< the token the intake posted START with
  std::uint32_t client_token_ = 0;  ///< the token the client sent
  std::uint32_t next_token_ = 1;

  protocol::PathSamples batch_{};  ///< decode scratch (too big for the stack of a poll loop)
  std::array<std::uint8_t, protocol::kMaxPayload> payload_{};
  std::array<std::uint8_t, protocol::kMaxFrame> frame_{};
};

}  // namespace arcsym::firmware
