#ifndef MRSLAM_SERVICES_WEB_WEB_SERVER_H_
#define MRSLAM_SERVICES_WEB_WEB_SERVER_H_

// The HTTP side of the live view, on cpp-httplib (Debian's libcpp-httplib-dev): the page
// and its script and style (compiled in from services/web/assets/, so nothing is loaded
// from anywhere else), GET /api/state (the view as JSON, once) and GET /events
// (server-sent events: the view every `period`, for as long as the page is open).

#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "common/status/status.h"
#include "common/time/time.h"

namespace httplib {
class Server;
}

namespace mrslam {

// "HOST:PORT" -> host and port; an error names what is wrong.
Status ParseListenAddress(const std::string& listen, std::string* host, int* port);

class WebServer {
 public:
  // `state` returns the view's JSON; it is called from the server's threads.
  WebServer(std::function<std::string()> state, Duration period);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  // Binds `listen` ("127.0.0.1:8480"; port 0 takes a free one) and serves on a thread of
  // its own. Fails when the address cannot be bound.
  Status Start(const std::string& listen);
  // Closes the listening socket and every open event stream. Idempotent.
  void Stop();
  int port() const { return port_; }

 private:
  void Routes();
  // Waits one period, or until Stop. Returns whether still serving.
  bool WaitPeriod();

  std::function<std::string()> state_;
  Duration period_;
  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;
  int port_ = 0;
  std::mutex mutex_;
  std::condition_variable stop_cv_;
  bool stopping_ = false;
};

}  // namespace mrslam

#endif  // MRSLAM_SERVICES_WEB_WEB_SERVER_H_
