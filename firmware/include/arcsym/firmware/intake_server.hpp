/// \file
/// IntakeServer: weldctl's path intake, a TCP server speaking the protocol of protocol.hpp, run on
/// its own non-real-time thread. It validates every path with PathValidator before a sample of
/// it enters the ring, posts START/STOP to the cycle (refuses RESET_FAULT) through the
/// CommandMailbox, and answers STATUS/TELEMETRY/RUN_END from the StatusBoard (which also gives it
/// the current joints a path is validated from).
///
/// After construction it does not allocate: fixed client slots, fixed buffers, poll() on at most
/// kMaxClients + 1 descriptors, IPv4 only (inet_pton; no getaddrinfo, the binary is static).
/// Bad input of any kind is answered with ERROR; it never stops the server.
///
/// With a key (config.intake_key set) every connection must first pass the handshake of
/// protocol_auth.hpp, and every frame after it must carry its tag and the next sequence number:
/// anything else is logged (stderr, one line) and the connection dropped (intake_server_auth.cpp).
/// Whether or not there is a key, config.intake_limits bound what one connection may take:
/// connections at once, bytes per frame, time to the handshake, idle time, time to finish a
/// frame (a client trickling bytes) and time its replies may wait unread (a client that reads
/// nothing); a client beyond a limit is logged and dropped. refusals() counts each kind.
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
#include "arcsym/firmware/protocol_auth.hpp"
#include "arcsym/firmware/protocol_cell.hpp"
#include "arcsym/firmware/protocol_messages.hpp"
#include "arcsym/firmware/weldctl_config.hpp"
#include "arcsym/kinematics/pipe_bride.hpp"

namespace arcsym::firmware {

/// Connections the intake dropped or turned away, by reason (read from any thread).
struct IntakeRefusals {
  std::atomic<std::uint32_t> unauthenticated{0};    ///< a frame other than the handshake's first
  std::atomic<std::uint32_t> bad_proof{0};          ///< the client's key proof is wrong
  std::atomic<std::uint32_t> bad_tag{0};            ///< a frame's tag (or CRC) fails: tampered
  std::atomic<std::uint32_t> bad_sequence{0};       ///< replayed or reordered
  std::atomic<std::uint32_t> oversize{0};           ///< a frame beyond server.max_frame_bytes
  std::atomic<std::uint32_t> handshake_timeout{0};  ///< no key proof (or HELLO) in time
  std::atomic<std::uint32_t> idle{0};               ///< no whole frame within idle_timeout_ms
  std::atomic<std::uint32_t> trickle{0};      ///< a frame not finished within frame_timeout_ms
  std::atomic<std::uint32_t> not_reading{0};  ///< replies not taken (send buffer full or stalled)
  std::atomic<std::uint32_t> too_many{0};     ///< turned away or evicted: all slots were taken
};

/// The path intake: a TCP server (non-blocking sockets, poll) on its own non-real-time thread that
/// validates paths with PathValidator and feeds the cycle through the path ring and the command
/// mailbox. All buffers are fixed at construction: serving never allocates; errors go to clients as
/// protocol errors, never as exceptions.
class IntakeServer {
 public:
  static constexpr std::size_t kMaxClients = kMaxIntakeClients;  ///< client slots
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
  /// Serves an already connected, non-blocking stream socket as a new client, as if accepted
  /// (the fuzz harness drives whole sessions over a socketpair this way, without TCP). Takes
  /// ownership of `fd`; `peer_ip`/`peer_port` (host order) name it in the log. False (fd closed,
  /// the newcomer told `busy`) when no slot is free.
  bool adopt(int fd, std::uint32_t peer_ip = 0, std::uint16_t peer_port = 0);

  /// The connections dropped or turned away so far, by reason.
  const IntakeRefusals& refusals() const { return refusals_; }
  /// Where refusals are logged (default 2, stderr; -1: nowhere).
  void set_log_fd(int fd) { log_fd_ = fd; }

 private:
  /// Where a connection is in the key handshake (open: no key configured).
  enum class Auth : std::uint8_t { open, await_hello, await_proof, done };

  struct Client {
    int fd = -1;
    Auth auth = Auth::open;
    std::uint32_t peer_ip = 0;  ///< host order, for the log
    std::uint16_t peer_port = 0;
    std::int64_t accepted_ms = 0;
    std::int64_t last_frame_ms = 0;      ///< the last whole frame taken
    std::int64_t partial_since_ms = -1;  ///< bytes of an unfinished frame wait since (-1: none)
    std::int64_t tx_progress_ms = 0;     ///< the replies last moved (or started waiting)
    std::array<std::uint8_t, protocol::kNonceSize> nonce_c{}, nonce_s{};
    protocol::HmacKey session;
    bool hello = false;
    bool shut = false;  ///< shut down for not reading: the next read closes it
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

  // Authentication and limits (intake_server_auth.cpp).
  /// The frame at the front of `data` has been decoded; checks it against the key handshake,
  /// tag and sequence. True: hand it to handle() with `payload_len`; false: it was consumed here
  /// (a handshake frame) or the connection was dropped (c.fd < 0).
  bool admit(std::size_t i, const protocol::Decoded& d, std::size_t& payload_len);
  /// A frame larger than max_frame_bytes announced at the front of `data` (dropped if so).
  bool oversize(std::size_t i, const std::uint8_t* data, std::size_t n);
  void check_limits(std::int64_t now);
  /// Logs why, counts it, sends what is pending (an ERROR) and closes the connection.
  void refuse(std::size_t i, std::atomic<std::uint32_t>& counter, const char* fmt, ...)
      __attribute__((format(printf, 4, 5)));
  void log_line(const char* fmt, ...) __attribute__((format(printf, 2, 3)));
  /// A free slot for a newcomer, evicting the oldest connection still before HELLO (if it has
  /// had 100 ms for it) when all max_clients are taken; nullptr when none can yield.
  Client* slot_for_newcomer();
  // Messages and the path (intake_server_path.cpp). handle() returns false to defer the frame.
  bool handle(std::size_t i, const protocol::FrameHeader& h, const std::uint8_t* payload);
  void on_hello(Client& c, const protocol::FrameHeader& h, const std::uint8_t* p);
  void on_path_begin(std::size_t i, const protocol::FrameHeader& h, const std::uint8_t* p);
  bool on_path_samples(std::size_t i, const protocol::FrameHeader& h, const std::uint8_t* p);
  void on_path_arc(std::size_t i, const protocol::FrameHeader& h, const std::uint8_t* p);
  void on_pipe_bride(std::size_t i, const protocol::FrameHeader& h, const std::uint8_t* p);
  bool on_path_end(std::size_t i, const protocol::FrameHeader& h, const std::uint8_t* p);
  void on_start(std::size_t i, const protocol::FrameHeader& h, const std::uint8_t* p);
  void on_stop(Client& c, const protocol::FrameHeader& h, const std::uint8_t* p);
  void on_reset(Client& c, const protocol::FrameHeader& h, const std::uint8_t* p);
  /// CELL_REQ: the part of the cell text from the asked offset on, as CELL_TEXT.
  void on_cell_req(Client& c, const protocol::FrameHeader& h, const std::uint8_t* p);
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
  protocol::IntakeKey key_;
  IntakeLimits limits_;
  IntakeRefusals refusals_;
  int log_fd_ = 2;
  double dt_;
  protocol::HelloAck hello_ack_;
  protocol::CellIdentity cell_;  ///< the cell's name, digest and text (written at start-up)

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
