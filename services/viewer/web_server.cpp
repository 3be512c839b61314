#include "web_server.hpp"

#include <libwebsockets.h>

#include <chrono>
#include <cstring>
#include <stdexcept>

namespace mc::viewer {

namespace {

int64_t now_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

int protocol_callback(lws* wsi, lws_callback_reasons reason, void* user, void* in, size_t len) {
  auto* server = static_cast<WebServer*>(lws_context_user(lws_get_context(wsi)));
  if (server) {
    const int r = server->handle(wsi, reason, in, len);
    if (r >= 0) return r;
  }
  return lws_callback_http_dummy(wsi, reason, user, in, len);
}

lws_protocols kProtocols[] = {
    {"http", protocol_callback, 0, 0, 0, nullptr, 0},
    {"mc-viewer", protocol_callback, 0, 1 << 16, 0, nullptr, 0},
    {nullptr, nullptr, 0, 0, 0, nullptr, 0},
};

}  // namespace

WebServer::WebServer(WebServerOptions options) : options_(std::move(options)) {
  lws_set_log_level(LLL_ERR, nullptr);
  static lws_http_mount mount;  // libwebsockets keeps the pointer; one server per process
  std::memset(&mount, 0, sizeof mount);
  mount.mountpoint = "/";
  mount.mountpoint_len = 1;
  mount.origin = options_.root.c_str();
  mount.def = "index.html";
  mount.origin_protocol = LWSMPRO_FILE;
  lws_context_creation_info info;
  std::memset(&info, 0, sizeof info);
  info.port = options_.port;  // 0: any free port
  info.iface = options_.bind.c_str();
  info.protocols = kProtocols;
  info.mounts = &mount;
  info.user = this;
  info.gid = static_cast<gid_t>(-1);
  info.uid = static_cast<uid_t>(-1);
  info.options = LWS_SERVER_OPTION_VALIDATE_UTF8;
  context_ = lws_create_context(&info);
  if (!context_)
    throw std::runtime_error("cannot listen on " + options_.bind + ":" + std::to_string(options_.port) +
                             " (in use, or not an address of this machine?)");
  lws_vhost* vh = lws_get_vhost_by_name(context_, "default");
  port_ = vh ? lws_get_vhost_listen_port(vh) : options_.port;
  thread_ = std::thread([this] {
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (stop_) break;
      }
      lws_service(context_, 0);
    }
  });
}

WebServer::~WebServer() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  lws_cancel_service(context_);
  if (thread_.joinable()) thread_.join();
  lws_context_destroy(context_);
}

void WebServer::set_layer(const std::string& name, std::string json) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Layer& l = layers_[name];
    if (l.json && *l.json == json) return;  // the same again (a map republished unchanged): nothing to send
    l.version = next_version_++;
    l.json = std::make_shared<const std::string>(std::move(json));
  }
  lws_cancel_service(context_);
}

void WebServer::set_state(std::string json) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    state_ = std::make_shared<const std::string>(std::move(json));
    ++state_version_;
  }
  lws_cancel_service(context_);
}

WebServer::Stats WebServer::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

void WebServer::send(lws* wsi, const std::string& text) {
  // libwebsockets wants LWS_PRE bytes of its own before the payload; what the socket does not
  // take now it keeps and sends before the connection is writable again.
  thread_local std::vector<unsigned char> buffer;
  buffer.resize(LWS_PRE + text.size());
  std::memcpy(buffer.data() + LWS_PRE, text.data(), text.size());
  lws_write(wsi, buffer.data() + LWS_PRE, text.size(), LWS_WRITE_TEXT);
  std::lock_guard<std::mutex> lock(mutex_);
  stats_.bytes_sent += static_cast<int64_t>(text.size());
}

int WebServer::on_writable(lws* wsi, Browser& b) {
  std::shared_ptr<const std::string> layer, state;
  bool more = false;
  int64_t wait_us = -1;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [name, l] : layers_) {  // the oldest change first would need no order: any
      if (b.layer_sent[name] >= l.version) continue;
      if (layer) {
        more = true;
        break;
      }
      layer = l.json;
      b.layer_sent[name] = l.version;
      ++stats_.layers_sent;
    }
    if (!layer && state_version_ > b.state_sent) {
      const int64_t period = static_cast<int64_t>(1e6 / options_.max_state_rate), now = now_us();
      if (now - b.last_state_us >= period) {
        state = state_;
        if (b.state_sent) stats_.states_skipped += static_cast<int64_t>(state_version_ - b.state_sent - 1);
        b.state_sent = state_version_;
        b.last_state_us = now;
        ++stats_.states_sent;
      } else {
        wait_us = period - (now - b.last_state_us);
      }
    }
    if (layer && state_version_ > b.state_sent) more = true;
  }
  if (layer) send(wsi, *layer);
  if (state) send(wsi, *state);
  if (more) lws_callback_on_writable(wsi);
  if (wait_us > 0) lws_set_timer_usecs(wsi, wait_us);
  return 0;
}

int WebServer::handle(lws* wsi, int reason, void* in, size_t len) {
  switch (reason) {
    case LWS_CALLBACK_EVENT_WAIT_CANCELLED:  // new data from set_layer() / set_state()
      lws_callback_on_writable_all_protocol(context_, &kProtocols[1]);
      return 0;
    case LWS_CALLBACK_ESTABLISHED: {
      browsers_[wsi] = Browser{};  // everything is new to it: all layers, the latest state
      std::lock_guard<std::mutex> lock(mutex_);
      stats_.browsers = static_cast<int>(browsers_.size());
      lws_callback_on_writable(wsi);
      return 0;
    }
    case LWS_CALLBACK_CLOSED: {
      browsers_.erase(wsi);
      std::lock_guard<std::mutex> lock(mutex_);
      stats_.browsers = static_cast<int>(browsers_.size());
      return 0;
    }
    case LWS_CALLBACK_SERVER_WRITEABLE: {
      auto it = browsers_.find(wsi);
      return it == browsers_.end() ? 0 : on_writable(wsi, it->second);
    }
    case LWS_CALLBACK_TIMER: lws_callback_on_writable(wsi); return 0;
    case LWS_CALLBACK_RECEIVE: {
      auto it = browsers_.find(wsi);
      if (it == browsers_.end()) return 0;
      std::string& rx = it->second.rx;
      if (rx.size() + len > (1u << 20)) {  // a page command is small: drop whatever this is
        rx.clear();
        return 0;
      }
      rx.append(static_cast<const char*>(in), len);
      if (lws_is_final_fragment(wsi)) {
        if (on_message_) on_message_(rx);
        rx.clear();
      }
      return 0;
    }
    default: return -1;  // the HTTP side: libwebsockets' file serving
  }
}

}  // namespace mc::viewer
