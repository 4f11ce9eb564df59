#include "common/metrics/metrics_server.h"

#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <limits>

#include "absl/strings/str_cat.h"
#include "common/grpc/grpc_util.h"
#include "common/status.h"
#include "prometheus/metric_family.h"
#include "prometheus/text_serializer.h"
#include "spdlog/spdlog.h"

namespace mpdqn::metrics {
namespace {

// The families one scrape serves, in prometheus-cpp's types (its TextSerializer writes them).
std::vector<prometheus::MetricFamily> Families(const MetricsServer::Collect& collect) {
    MetricsWriter w;
    collect(w);
    std::vector<prometheus::MetricFamily> out;
    for (const auto& [name, f] : w.families()) {
      prometheus::MetricFamily family;
      family.name = name;
      family.help = f.help;
      family.type = f.type == 0   ? prometheus::MetricType::Gauge
                    : f.type == 1 ? prometheus::MetricType::Counter
                                  : prometheus::MetricType::Histogram;
      for (const MetricsWriter::Sample& s : f.samples) {
        prometheus::ClientMetric m;
        for (const auto& [k, v] : s.labels) m.label.push_back({k, v});
        if (f.type == 0) {
          m.gauge.value = s.value;
        } else if (f.type == 1) {
          m.counter.value = s.value;
        } else {
          m.histogram.sample_count = s.histogram.count;
          m.histogram.sample_sum = s.histogram.sum_seconds;
          for (size_t i = 0; i < s.histogram.cumulative.size(); ++i) {
            prometheus::ClientMetric::Bucket b;
            b.cumulative_count = s.histogram.cumulative[i];
            b.upper_bound = i < s.histogram.bounds.size() ? s.histogram.bounds[i]
                                                          : std::numeric_limits<double>::infinity();
            m.histogram.bucket.push_back(b);
          }
        }
        family.metric.push_back(std::move(m));
      }
      out.push_back(std::move(family));
    }
    return out;
}

// Answers one HTTP request on `fd`: GET /metrics → the text exposition format; anything else
// 404 or 405. Bounded: 8 KiB of request, 2 s to send it; then the connection is closed.
void Serve(int fd, const MetricsServer::Collect& collect) {
  timeval timeout{2, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof(timeout));
  setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &timeout, sizeof(timeout));
  std::string request;
  char buffer[1024];
  while (request.size() < 8192 && request.find("\r\n\r\n") == std::string::npos) {
    const ssize_t n = ::recv(fd, buffer, sizeof(buffer), 0);
    if (n <= 0) return;
    request.append(buffer, static_cast<size_t>(n));
  }
  const std::string line = request.substr(0, request.find("\r\n"));
  std::string status = "200 OK", body;
  if (line.rfind("GET ", 0) != 0) {
    status = "405 Method Not Allowed";
    body = "only GET /metrics\n";
  } else if (line.rfind("GET /metrics ", 0) != 0 && line.rfind("GET /metrics?", 0) != 0) {
    status = "404 Not Found";
    body = "see /metrics\n";
  } else {
    body = prometheus::TextSerializer().Serialize(Families(collect));
  }
  const std::string response = absl::StrCat(
      "HTTP/1.1 ", status, "\r\nContent-Type: text/plain; version=0.0.4; charset=utf-8\r\n",
      "Content-Length: ", body.size(), "\r\nConnection: close\r\n\r\n", body);
  size_t sent = 0;
  while (sent < response.size()) {
    const ssize_t n = ::send(fd, response.data() + sent, response.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) return;
    sent += static_cast<size_t>(n);
  }
}

}  // namespace

MetricsWriter::Family& MetricsWriter::Get(const std::string& name, const std::string& help,
                                          int type) {
  Family& f = families_[name];
  if (f.samples.empty()) {
    f.help = help;
    f.type = type;
  }
  return f;
}

void MetricsWriter::Gauge(const std::string& name, const std::string& help, double value,
                          const Labels& labels) {
  Get(name, help, 0).samples.push_back({labels, value, {}});
}

void MetricsWriter::Counter(const std::string& name, const std::string& help, double value,
                            const Labels& labels) {
  Get(name, help, 1).samples.push_back({labels, value, {}});
}

void MetricsWriter::Histogram(const std::string& name, const std::string& help,
                              const LatencyHistogram::Snapshot& snapshot, const Labels& labels) {
  Get(name, help, 2).samples.push_back({labels, 0.0, snapshot});
}

absl::Status MetricsConfig::Validate() const {
  if (port < -1 || port > 65535) {
    return absl::InvalidArgumentError(
        absl::StrCat("--metrics_port ", port, " is outside -1..65535 (0 = off, -1 = any free)"));
  }
  if (address.empty()) return absl::InvalidArgumentError("--metrics_address is empty");
  return absl::OkStatus();
}

absl::StatusOr<std::unique_ptr<MetricsServer>> MetricsServer::Start(const MetricsConfig& config,
                                                                    Collect collect) {
  MPDQN_RETURN_IF_ERROR(config.Validate());
  if (config.port == 0) return std::unique_ptr<MetricsServer>();
  if (!IsLoopbackAddress(config.address)) {
    spdlog::warn("metrics endpoint on non-loopback {}: /metrics has no authentication",
                 config.address);
  }
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE;
  addrinfo* found = nullptr;
  const std::string port = std::to_string(config.port < 0 ? 0 : config.port);
  if (int e = getaddrinfo(config.address.c_str(), port.c_str(), &hints, &found); e != 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("--metrics_address '", config.address, "': ", gai_strerror(e)));
  }
  int fd = ::socket(found->ai_family, found->ai_socktype | SOCK_CLOEXEC, 0);
  const int one = 1;
  if (fd >= 0) setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  const bool bound = fd >= 0 && ::bind(fd, found->ai_addr, found->ai_addrlen) == 0 &&
                     ::listen(fd, 16) == 0;
  const std::string error = std::strerror(errno);
  freeaddrinfo(found);
  if (!bound) {
    if (fd >= 0) ::close(fd);
    return absl::UnavailableError(absl::StrCat("metrics endpoint on ", config.address, ":", port,
                                               ": ", error));
  }
  sockaddr_storage addr{};
  socklen_t len = sizeof(addr);
  getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  std::unique_ptr<MetricsServer> server(new MetricsServer());
  server->fd_ = fd;
  server->port_ = ntohs(addr.ss_family == AF_INET6
                            ? reinterpret_cast<sockaddr_in6*>(&addr)->sin6_port
                            : reinterpret_cast<sockaddr_in*>(&addr)->sin_port);
  server->thread_ = std::thread([s = server.get(), collect = std::move(collect)] {
    while (!s->stop_) {
      pollfd p{s->fd_, POLLIN, 0};
      if (::poll(&p, 1, 200) <= 0) continue;
      const int client = ::accept4(s->fd_, nullptr, nullptr, SOCK_CLOEXEC);
      if (client < 0) continue;
      Serve(client, collect);
      ::close(client);
    }
  });
  if (!config.port_file.empty()) WritePortFile(config.port_file, server->port_);
  spdlog::info("metrics on http://{}:{}/metrics", config.address, server->port_);
  return server;
}

MetricsServer::~MetricsServer() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace mpdqn::metrics
