// mc_recorder [--lcm-url URL] [--name NAME] [--channels REGEX] [--decimate CHANNEL=N]...
//             [--min-free-mb N] FILE:
// lcm-logger under watch. It records the bus into FILE (strftime patterns allowed) and says on
// MC_STATUS, once a second, how much it has recorded and how much room is left; when lcm-logger
// stops (a full disk, a path it cannot write) the status turns ERROR with lcm-logger's own last
// words, so that a recording that ended is never silent. SIGINT or SIGTERM stop both.
//
// --decimate CHANNEL=N keeps every Nth message of CHANNEL (depth images: 20 MB/s at 30 Hz):
// lcm-logger leaves CHANNEL out, this process writes every Nth message of it with its receive
// time into FILE.decimated, and at the stop merges that into FILE in time order, so that FILE is
// one ordinary log.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "log_merge.hpp"
#include "mc/runtime/service.hpp"

extern char** environ;

namespace {

struct Args {
  mc::rt::ServiceOptions service;
  std::string file, channels;
  std::map<std::string, int> decimate;  // channel -> keep every Nth
  double min_free_mb = 2048;
};

// "CHANNEL=N", N >= 2, CHANNEL a whole channel name (letters, digits, _)
std::pair<std::string, int> parse_decimation(const std::string& s) {
  const size_t eq = s.find('=');
  const std::string channel = s.substr(0, eq);
  bool word = !channel.empty();
  for (char c : channel) word &= std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  char* end = nullptr;
  const long n = eq == std::string::npos ? 0 : std::strtol(s.c_str() + eq + 1, &end, 10);
  if (!word || eq == std::string::npos || *end != '\0' || n < 2 || n > 1000000)
    throw std::invalid_argument("--decimate needs CHANNEL=N with a channel name and N >= 2 (every Nth kept), not '" +
                                s + "'");
  return {channel, static_cast<int>(n)};
}

// lcm-logger's channel regex (LCM anchors it to whole names; GLib's PCRE has lookahead): the
// given one, or every channel, without the decimated ones
std::string logger_regex(const Args& a) {
  if (a.decimate.empty()) return a.channels;
  std::string names;
  for (const auto& [channel, n] : a.decimate) names += (names.empty() ? "" : "|") + channel;
  return "(?!(?:" + names + ")$)(?:" + (a.channels.empty() ? std::string(".*") : a.channels) + ")";
}

// Every Nth message of each decimated channel, with its receive time, into one log
class Decimator {
 public:
  Decimator(const Args& a) : path_(a.file + ".decimated"), log_(path_, "w"), every_(a.decimate) {
    if (!log_.good()) throw std::runtime_error("cannot write " + path_);
  }
  const std::string& path() const { return path_; }
  int64_t kept() const { return kept_; }
  int64_t heard() const { return heard_; }
  void on_message(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    if (stopped_ || heard_++ % every_[channel] != 0) return;
    lcm::LogEvent e{};
    e.eventnum = kept_++;
    e.timestamp = rbuf->recv_utime;
    e.channel = channel;
    e.datalen = static_cast<int32_t>(rbuf->data_size);
    e.data = rbuf->data;
    log_.writeEvent(&e);
  }
  void stop() { stopped_ = true; }

 private:
  std::string path_;
  lcm::LogFile log_;
  std::map<std::string, int> every_;
  int64_t heard_ = 0, kept_ = 0;
  bool stopped_ = false;
};

Args parse(int argc, char** argv) {
  Args a;
  a.service.name = "lcm_logger";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--lcm-url")
      a.service.lcm_url = value();
    else if (arg == "--name")
      a.service.name = value();
    else if (arg == "--channels")
      a.channels = value();
    else if (arg == "--decimate")
      a.decimate.insert(parse_decimation(value()));
    else if (arg == "--min-free-mb")
      a.min_free_mb = std::stod(value());
    else if (!arg.empty() && arg[0] == '-')
      throw std::invalid_argument("unknown option " + arg);
    else if (a.file.empty())
      a.file = arg;
    else
      throw std::invalid_argument("one FILE only");
  }
  if (a.file.empty()) throw std::invalid_argument("which FILE?");
  if (!(a.min_free_mb >= 0)) throw std::invalid_argument("--min-free-mb must be >= 0");
  // The name now, as lcm-logger --strftime would: the file this process watches.
  char buf[4096];
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  if (std::strftime(buf, sizeof buf, a.file.c_str(), &local) == 0) throw std::invalid_argument("FILE is too long");
  a.file = buf;
  return a;
}

std::string directory_of(const std::string& file) {
  const size_t slash = file.rfind('/');
  return slash == std::string::npos ? "." : slash == 0 ? "/" : file.substr(0, slash);
}

double megabytes(double bytes) {
  return bytes / (1024.0 * 1024.0);
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  try {
    a = parse(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr,
                 "mc_recorder: %s\nusage: mc_recorder [--lcm-url URL] [--name NAME] [--channels REGEX] "
                 "[--decimate CHANNEL=N]... [--min-free-mb N] FILE\n",
                 e.what());
    return 2;
  }
  try {
    mc::rt::Service svc(a.service, mc::rt::Config(mc::rt::ConfigSchema{}));
    // lcm-logger with its stdout and stderr into a pipe: its last line says why it stopped.
    int out[2];
    if (pipe(out) != 0) throw std::runtime_error("pipe failed");
    fcntl(out[0], F_SETFL, O_NONBLOCK);
    posix_spawn_file_actions_t io;
    posix_spawn_file_actions_init(&io);
    posix_spawn_file_actions_adddup2(&io, out[1], 1);
    posix_spawn_file_actions_adddup2(&io, out[1], 2);
    posix_spawn_file_actions_addclose(&io, out[0]);
    std::vector<std::string> args = {"lcm-logger", "--quiet"};
    if (!a.service.lcm_url.empty()) args.push_back("--lcm-url=" + a.service.lcm_url);
    if (const std::string regex = logger_regex(a); !regex.empty()) args.insert(args.end(), {"-c", regex});
    args.push_back(a.file);
    std::vector<char*> cargs;
    for (auto& s : args) cargs.push_back(s.data());
    cargs.push_back(nullptr);
    pid_t logger = -1;
    const int spawned = posix_spawnp(&logger, "lcm-logger", &io, nullptr, cargs.data(), environ);
    posix_spawn_file_actions_destroy(&io);
    close(out[1]);
    if (spawned != 0) throw std::runtime_error("cannot start lcm-logger: " + std::string(std::strerror(spawned)));

    std::unique_ptr<Decimator> decimator;
    if (!a.decimate.empty()) {
      decimator = std::make_unique<Decimator>(a);
      for (const auto& [channel, n] : a.decimate)
        svc.lcm().subscribe(channel, &Decimator::on_message, decimator.get())->setQueueCapacity(8);
    }
    std::string said, last_line;  // lcm-logger's output, and its last non-empty line
    bool stopped = false;
    auto read_output = [&] {
      char buf[512];
      for (ssize_t n; (n = read(out[0], buf, sizeof buf)) > 0;) said.append(buf, static_cast<size_t>(n));
      size_t end = said.find_last_not_of("\n ");
      if (end == std::string::npos) return;
      const size_t start = said.rfind('\n', end);
      last_line = said.substr(start == std::string::npos ? 0 : start + 1,
                              end - (start == std::string::npos ? 0 : start + 1) + 1);
      if (said.size() > 8192) said.erase(0, said.size() - 4096);
    };
    auto check = [&] {
      read_output();
      struct stat st {};
      const double size = ::stat(a.file.c_str(), &st) == 0 ? static_cast<double>(st.st_size) : 0.0;
      struct statvfs fs {};
      const bool have_fs = statvfs(directory_of(a.file).c_str(), &fs) == 0;
      const double free_bytes = have_fs ? static_cast<double>(fs.f_bavail) * static_cast<double>(fs.f_frsize) : 0.0;
      char line[1024];
      if (!stopped) {
        int status = 0;
        if (waitpid(logger, &status, WNOHANG) == logger) {
          stopped = true;
          if (decimator) decimator->stop();
          read_output();
          std::snprintf(line, sizeof line, "lcm-logger stopped (%s %d): %s; %s holds %.1f MB, %.1f MB free",
                        WIFEXITED(status) ? "exit" : "signal",
                        WIFEXITED(status) ? WEXITSTATUS(status) : WTERMSIG(status),
                        last_line.empty() ? "it said nothing" : last_line.c_str(), a.file.c_str(), megabytes(size),
                        megabytes(free_bytes));
          return svc.set_state(mc::rt::Service::State::kError, line);
        }
      }
      if (stopped) return;
      if (have_fs && megabytes(free_bytes) < a.min_free_mb) {
        // Stop before the disk is full: a full disk stops every other process's logs and files.
        kill(logger, SIGINT);
        waitpid(logger, nullptr, 0);
        stopped = true;
        if (decimator) decimator->stop();
        std::snprintf(line, sizeof line,
                      "recording stopped: %s holds %.1f MB and only %.1f MB are free on its disk (--min-free-mb "
                      "%.0f): the disk is not filled",
                      a.file.c_str(), megabytes(size), megabytes(free_bytes), a.min_free_mb);
        return svc.set_state(mc::rt::Service::State::kError, line);
      }
      std::string decimated;
      if (decimator) {
        struct stat ds {};
        const double dsize = ::stat(decimator->path().c_str(), &ds) == 0 ? static_cast<double>(ds.st_size) : 0.0;
        decimated = " and " + std::to_string(decimator->kept()) + " of " + std::to_string(decimator->heard()) +
                    " decimated messages (" + std::to_string(static_cast<int>(megabytes(dsize))) + " MB)";
      }
      std::snprintf(line, sizeof line, "recording %s: %.1f MB%s, %.0f MB free", a.file.c_str(), megabytes(size),
                    decimated.c_str(), megabytes(free_bytes));
      svc.set_state(mc::rt::Service::State::kOk, line);
    };
    svc.every(1.0, check);
    svc.every(0.1, [&] {  // an exit is reported within 0.1 s, not at the next heartbeat
      siginfo_t info{};
      if (!stopped && waitid(P_PID, static_cast<id_t>(logger), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
          info.si_pid == logger)
        check();
    });
    const int rc = svc.run();
    if (!stopped) {  // SIGINT: lcm-logger closes its file
      kill(logger, SIGINT);
      waitpid(logger, nullptr, 0);
    }
    close(out[0]);
    if (decimator) {  // one log: the decimated channels merged into lcm-logger's in time order
      const std::string side = decimator->path(), merging = a.file + ".merging";
      decimator.reset();  // closes the side log
      const auto n = mc::tools::merge_logs(a.file, side, merging);
      if (std::rename(merging.c_str(), a.file.c_str()) != 0)
        throw std::runtime_error("cannot rename " + merging + " to " + a.file + ": " + std::strerror(errno));
      std::remove(side.c_str());
      std::fprintf(stderr, "mc_recorder: %s holds %lld events and %lld decimated ones\n", a.file.c_str(),
                   static_cast<long long>(n.first), static_cast<long long>(n.second));
    }
    return rc;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mc_recorder: %s\n", e.what());
    return 1;
  }
}
