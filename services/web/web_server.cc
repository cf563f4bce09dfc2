#include "services/web/web_server.h"

#include <httplib.h>

#include <charconv>
#include <chrono>

#include "services/web/web_assets.h"

namespace mrslam {
namespace {
// Each open page holds one thread for its event stream; the default pool (8 here) would
// let a ninth tablet wait.
constexpr size_t kServerThreads = 32;
}  // namespace

Status ParseListenAddress(const std::string& listen, std::string* host, int* port) {
  const size_t colon = listen.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == listen.size()) {
    return Status::Error("listen: \"" + listen + "\" is not HOST:PORT");
  }
  int value = -1;
  const char* first = listen.data() + colon + 1;
  const char* last = listen.data() + listen.size();
  const auto [end, ec] = std::from_chars(first, last, value);
  if (ec != std::errc() || end != last || value < 0 || value > 65535) {
    return Status::Error("listen: port \"" + listen.substr(colon + 1) + "\" is not 0-65535");
  }
  *host = listen.substr(0, colon);
  *port = value;
  return Status::Ok();
}

WebServer::WebServer(std::function<std::string()> state, Duration period)
    : state_(std::move(state)), period_(period), server_(std::make_unique<httplib::Server>()) {
  server_->new_task_queue = [] { return new httplib::ThreadPool(kServerThreads); };
  Routes();
}

WebServer::~WebServer() { Stop(); }

void WebServer::Routes() {
  for (const WebAsset& asset : WebAssets()) {
    server_->Get(asset.path, [&asset](const httplib::Request&, httplib::Response& res) {
      res.set_content(asset.body, asset.content_type);
    });
  }
  server_->Get("/api/state", [this](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_content(state_(), "application/json");
  });
  server_->Get("/events", [this](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_chunked_content_provider("text/event-stream",
                                     [this](size_t, httplib::DataSink& sink) {
                                       const std::string event = "data: " + state_() + "\n\n";
                                       if (!sink.write(event.data(), event.size())) return false;
                                       return WaitPeriod();
                                     });
  });
}

bool WebServer::WaitPeriod() {
  std::unique_lock<std::mutex> lock(mutex_);
  stop_cv_.wait_for(lock, std::chrono::nanoseconds(period_.ns()),
                    [this] { return stopping_; });
  return !stopping_;
}

Status WebServer::Start(const std::string& listen) {
  std::string host;
  int port = 0;
  Status status = ParseListenAddress(listen, &host, &port);
  if (!status.ok()) return status;
  if (port == 0) {
    port_ = server_->bind_to_any_port(host);
  } else {
    port_ = server_->bind_to_port(host, port) ? port : -1;
  }
  if (port_ <= 0) return Status::Error("listen: cannot bind " + listen);
  thread_ = std::thread([this] { server_->listen_after_bind(); });
  // httplib's stop() does nothing until the loop runs: wait for it, so that a Stop right
  // after Start is not lost.
  for (int i = 0; i < 1000 && !server_->is_running(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return Status::Ok();
}

void WebServer::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  stop_cv_.notify_all();
  server_->stop();
  if (thread_.joinable()) thread_.join();
}

}  // namespace mrslam
