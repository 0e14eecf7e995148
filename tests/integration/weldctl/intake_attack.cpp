// A hostile client of weldctl's path intake: until killed (or --seconds pass) it keeps N
// connections to HOST:PORT open and busy: a third send garbage, a third trickle one byte of a
// frame at a time, a third connect and say nothing; whichever the server drops is reopened.
// Prints how many connections it opened and how many the server closed. Test code only.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_term(int) {
  g_stop = 1;
}

int open_one(const sockaddr_in& a) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK, 0);
  if (fd < 0) return -1;
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0 && errno != EINPROGRESS) {
    ::close(fd);
    return -1;
  }
  return fd;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: intake_attack PORT CONNECTIONS [SECONDS]\n");
    return 2;
  }
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(std::atoi(argv[1])));
  ::inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
  const int n = std::atoi(argv[2]);
  const double seconds = argc > 3 ? std::atof(argv[3]) : 1e9;
  std::signal(SIGTERM, on_term);
  std::signal(SIGINT, on_term);
  std::signal(SIGPIPE, SIG_IGN);
  std::vector<int> fds(static_cast<std::size_t>(n), -1);
  std::vector<std::size_t> sent(fds.size(), 0);
  // A frame header announcing a full-size PATH_SAMPLES: what a trickler sends one byte at a time.
  const unsigned char header[] = {'A', 'W', 'L', 'D', 1, 0x03, 1, 0, 0, 0, 0x00, 0x0F};
  const char garbage[] = "GET / HTTP/1.1\r\nHost: weldctl\r\n\r\n\x01\x02\xff\xfe AWLD\x01\x07";
  unsigned long opened = 0, closed = 0;
  const auto t0 = std::chrono::steady_clock::now();
  while (!g_stop) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > seconds)
      break;
    for (std::size_t i = 0; i < fds.size(); ++i) {
      if (fds[i] < 0) {
        fds[i] = open_one(a);
        sent[i] = 0;
        if (fds[i] >= 0) ++opened;
        continue;
      }
      char sink[4096];
      const ssize_t got = ::recv(fds[i], sink, sizeof sink, MSG_DONTWAIT);
      const bool gone = got == 0 || (got < 0 && errno != EAGAIN && errno != EWOULDBLOCK &&
                                     errno != ENOTCONN && errno != EINPROGRESS);
      ssize_t w = 1;
      if (!gone) {
        if (i % 3 == 0) {
          w = ::send(fds[i], garbage, sizeof garbage - 1, MSG_NOSIGNAL | MSG_DONTWAIT);
        } else if (i % 3 == 1) {
          const unsigned char b = sent[i] < sizeof header ? header[sent[i]] : 0x55;
          w = ::send(fds[i], &b, 1, MSG_NOSIGNAL | MSG_DONTWAIT);
          if (w == 1) ++sent[i];
        }
      }
      if (gone || (w < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != ENOTCONN)) {
        ::close(fds[i]);
        fds[i] = -1;
        ++closed;
      }
    }
    ::poll(nullptr, 0, 20);  // the pace: each trickler writes ~50 bytes a second
  }
  for (int fd : fds)
    if (fd >= 0) ::close(fd);
  std::printf("intake_attack: %lu connections opened, %lu closed by the server\n", opened, closed);
  return 0;
}
