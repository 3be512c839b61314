// The viewer's HTTP and WebSocket server (libwebsockets): serves the page's files and streams
// JSON messages to every browser connected on the "mc-viewer" protocol.
//  - Layers (the model, the scene, the map, plans, status) are sent to a browser once per change
//    (a layer set again unchanged is not sent), and all of them to a browser that (re)connects.
//  - The state is a latest-only stream: a browser gets at most `max_state_rate` states per second
//    and only the newest; a slow browser skips states, nothing queues, the services never wait.
// Thread-safe: set_layer() and set_state() may be called from any thread; the server runs its own.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

struct lws;
struct lws_context;

namespace mc::viewer {

struct WebServerOptions {
  std::string bind = "127.0.0.1";  // address to listen on
  int port = 8765;                 // 0: any free port (see port())
  std::string root;                // directory of index.html and the scripts
  double max_state_rate = 60;      // [Hz] per browser
};

class WebServer {
 public:
  // Throws std::runtime_error with the reason when it cannot listen.
  explicit WebServer(WebServerOptions options);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  int port() const { return port_; }
  void set_layer(const std::string& name, std::string json);
  void set_state(std::string json);
  // A browser's text message (the page's commands) to `fn`, on the server's thread.
  void on_message(std::function<void(const std::string&)> fn) { on_message_ = std::move(fn); }

  struct Stats {
    int browsers = 0;
    int64_t states_sent = 0, layers_sent = 0, bytes_sent = 0, states_skipped = 0;
  };
  Stats stats() const;

  // libwebsockets' callback for this server's connections (called on the server's thread).
  int handle(lws* wsi, int reason, void* in, size_t len);

 private:
  struct Browser {
    std::map<std::string, uint64_t> layer_sent;  // version of each layer it has
    uint64_t state_sent = 0;
    int64_t last_state_us = 0;  // steady clock
    std::string rx;             // a message arriving in fragments
  };
  struct Layer {
    uint64_t version = 0;
    std::shared_ptr<const std::string> json;
  };
  int on_writable(lws* wsi, Browser& b);
  void send(lws* wsi, const std::string& text);

  WebServerOptions options_;
  lws_context* context_ = nullptr;
  int port_ = 0;
  std::thread thread_;
  bool stop_ = false;  // guarded by mutex_

  mutable std::mutex mutex_;
  std::map<std::string, Layer> layers_;
  uint64_t next_version_ = 1;
  std::shared_ptr<const std::string> state_;
  uint64_t state_version_ = 0;
  Stats stats_;

  std::map<lws*, Browser> browsers_;  // the server thread's only
  std::function<void(const std::string&)> on_message_;
};

}  // namespace mc::viewer
