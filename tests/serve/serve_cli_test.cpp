// `scanmend serve` as a process: it prints its address once it listens, listens on 127.0.0.1
// only, answers, and exits 0 on SIGTERM.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>

#include "serve_fixture.h"

// After Eigen: httplib.h pulls in <resolv.h>, whose `_res` macro breaks Eigen's headers.
#include <httplib.h>

namespace scanmend {
namespace {

/// Reads one line from `fd`, waiting at most `seconds`; empty on timeout or end of file.
std::string read_line(int fd, int seconds) {
  std::string line;
  char c = 0;
  while (true) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, seconds * 1000) <= 0) return {};
    if (::read(fd, &c, 1) != 1) return {};
    if (c == '\n') return line;
    line += c;
  }
}

/// True when /proc/net/tcp lists a listening socket on `port` bound to 127.0.0.1 and none bound
/// to another address.
bool listens_on_loopback_only(int port) {
  std::ifstream in("/proc/net/tcp");
  std::string line;
  std::getline(in, line);  // header
  bool loopback = false, other = false;
  char wanted[8];
  std::snprintf(wanted, sizeof(wanted), "%04X", port);
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string slot, local, remote, state;
    s >> slot >> local >> remote >> state;
    if (state != "0A" || local.substr(local.find(':') + 1) != wanted) continue;
    (local.starts_with("0100007F:") ? loopback : other) = true;
  }
  return loopback && !other;
}

TEST(ServeCli, PrintsItsAddressServesOnLoopbackAndStopsOnSigterm) {
  int out[2];
  ASSERT_EQ(::pipe(out), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::dup2(out[1], STDOUT_FILENO);
    ::close(out[0]);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, STDERR_FILENO);
    ::execl(SCANMEND_CLI, SCANMEND_CLI, "--quiet", "serve", SCANMEND_SAMPLE_PLY, "--holes",
            SCANMEND_SAMPLE_HOLES, "--port", "0", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(out[1]);
  const std::string line = read_line(out[0], 120);
  const std::string prefix = "scanmend serve: http://127.0.0.1:";
  ASSERT_TRUE(line.starts_with(prefix) && line.ends_with("/")) << "printed: " << line;
  const int port = std::stoi(line.substr(prefix.size()));
  EXPECT_TRUE(listens_on_loopback_only(port));

  httplib::Client client("127.0.0.1", port);
  const auto cloud = client.Get("/api/cloud");
  ASSERT_TRUE(cloud);
  EXPECT_EQ(cloud->status, 200);
  EXPECT_EQ(nlohmann::json::parse(cloud->body)["points"], 4299);
  const auto page = client.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_EQ(page->get_header_value("Content-Type").rfind("text/html", 0), 0u);
  const auto save = client.Post("/api/save", "{}", "application/json");
  ASSERT_TRUE(save);
  EXPECT_EQ(save->status, 409);  // no --output: nothing is written

  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  ::close(out[0]);
}

}  // namespace
}  // namespace scanmend
