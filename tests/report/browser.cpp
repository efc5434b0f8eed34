// A small DevTools-protocol client over Chromium's --remote-debugging-pipe (fd 3: commands in,
// fd 4: replies and events out, each message JSON terminated by NUL).
#include "browser.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace upanel::testing {
namespace fs = std::filesystem;
using Json = nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

/// A4 width minus the report's @page margins (210 mm - 2 x 12 mm) at 96 CSS px per inch.
constexpr int kPrintContentWidth = 703;
/// Time the page gets to react to a viewport or media change (plots redraw) [ms].
constexpr int kSettleMilliseconds = 600;

class Session {
 public:
  Session(const BrowserOptions& o, std::function<void(const Json&)> on_event)
      : deadline_(Clock::now() + std::chrono::milliseconds(static_cast<long>(o.timeout_seconds * 1000))),
        on_event_(std::move(on_event)) {
    signal(SIGPIPE, SIG_IGN);
    int to_browser[2], from_browser[2];
    if (pipe(to_browser) != 0 || pipe(from_browser) != 0) throw std::runtime_error("pipe() failed");
    profile_ = (fs::path(o.work_dir) / "chromium-profile").string();
    fs::remove_all(profile_);
    fs::create_directories(profile_);
    log_path_ = (fs::path(o.work_dir) / "chromium.log").string();
    const std::vector<std::string> args{
        o.chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync",
        "--user-data-dir=" + profile_, "--remote-debugging-pipe",
        // WebGL (the 3-D view) on the CPU: SwiftShader no longer starts without this flag.
        "--enable-unsafe-swiftshader", "--hide-scrollbars", "--mute-audio", "--disable-extensions",
        "--no-default-browser-check", "about:blank"};
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("fork() failed");
    if (pid_ == 0) {
      dup2(to_browser[0], 3);
      dup2(from_browser[1], 4);
      const int log = open(log_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (log >= 0) {
        dup2(log, 1);
        dup2(log, 2);
      }
      for (int fd = 5; fd < 256; ++fd) close(fd);
      std::vector<char*> argv;
      for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    close(to_browser[0]);
    close(from_browser[1]);
    write_fd_ = to_browser[1];
    read_fd_ = from_browser[0];
  }

  ~Session() {
    if (write_fd_ >= 0) close(write_fd_);
    if (read_fd_ >= 0) close(read_fd_);
    if (pid_ > 0) {
      // Give Browser.close a moment, then make sure the process we started is gone.
      for (int i = 0; i < 50; ++i) {
        if (waitpid(pid_, nullptr, WNOHANG) == pid_) {
          pid_ = -1;
          break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
      if (pid_ > 0) {
        kill(pid_, SIGKILL);
        waitpid(pid_, nullptr, 0);
      }
    }
    std::error_code ec;
    fs::remove_all(profile_, ec);
  }

  [[nodiscard]] std::string log() const {
    std::ifstream in(log_path_);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

  /// Sends a command and waits for its reply, dispatching events that arrive meanwhile.
  Json call(const std::string& method, const Json& params = Json::object(), const std::string& session = "") {
    const int id = next_id_++;
    Json message{{"id", id}, {"method", method}, {"params", params}};
    if (!session.empty()) message["sessionId"] = session;
    const std::string text = message.dump() + '\0';
    std::size_t sent = 0;
    while (sent < text.size()) {
      const ssize_t n = write(write_fd_, text.data() + sent, text.size() - sent);
      if (n <= 0) throw std::runtime_error("Chromium closed its DevTools pipe (" + method + ")\n" + log());
      sent += static_cast<std::size_t>(n);
    }
    for (;;) {
      const Json reply = next_message(method);
      if (reply.contains("id") && reply["id"] == id) {
        if (reply.contains("error")) throw std::runtime_error(method + ": " + reply["error"].dump());
        return reply.value("result", Json::object());
      }
      if (reply.contains("method")) on_event_(reply);
    }
  }

  /// Waits until an event satisfies `done`.
  void wait_for(const std::function<bool(const Json&)>& done, const std::string& what) {
    for (;;) {
      const Json m = next_message(what);
      if (m.contains("method")) {
        on_event_(m);
        if (done(m)) return;
      }
    }
  }

 private:
  Json next_message(const std::string& what) {
    for (;;) {
      const std::size_t nul = buffer_.find('\0');
      if (nul != std::string::npos) {
        const std::string text = buffer_.substr(0, nul);
        buffer_.erase(0, nul + 1);
        return Json::parse(text);
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline_ - Clock::now()).count();
      if (left <= 0) throw std::runtime_error("Chromium did not answer in time (waiting for " + what + ")\n" + log());
      pollfd p{read_fd_, POLLIN, 0};
      const int r = poll(&p, 1, static_cast<int>(left));
      if (r < 0) throw std::runtime_error("poll() failed");
      if (r == 0) continue;
      char chunk[65536];
      const ssize_t n = read(read_fd_, chunk, sizeof chunk);
      if (n <= 0) throw std::runtime_error("Chromium exited (waiting for " + what + ")\n" + log());
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }

  Clock::time_point deadline_;
  std::function<void(const Json&)> on_event_;
  std::string profile_;
  std::string log_path_;
  pid_t pid_ = -1;
  int write_fd_ = -1;
  int read_fd_ = -1;
  int next_id_ = 1;
  std::string buffer_;
};

std::string console_text(const Json& params) {
  std::string text;
  for (const Json& a : params.value("args", Json::array())) {
    if (!text.empty()) text += " ";
    if (a.contains("value"))
      text += a["value"].is_string() ? a["value"].get<std::string>() : a["value"].dump();
    else
      text += a.value("description", a.value("type", std::string("?")));
  }
  return text;
}

bool allowed_scheme(const std::string& url) {
  for (const char* scheme : {"data:", "blob:", "file:", "about:"})
    if (url.rfind(scheme, 0) == 0) return true;
  return false;
}

std::string short_url(const std::string& url) { return url.size() > 120 ? url.substr(0, 120) + "..." : url; }

void write_binary(const std::string& path, const std::string& bytes) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path);
}

}  // namespace

std::string base64_decode(const std::string& text) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::string out;
  int bits = 0, buffer = 0;
  for (const char c : text) {
    if (c == '=' || c == '\n' || c == '\r') continue;
    const int v = value(c);
    if (v < 0) throw std::invalid_argument("base64_decode: bad character");
    buffer = (buffer << 6) | v;
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((buffer >> bits) & 0xFF);
    }
  }
  return out;
}

BrowserResult open_in_chromium(const std::string& url, const std::string& init_script,
                               const std::string& probe_expression, const BrowserOptions& o) {
  BrowserResult result;
  std::map<std::string, std::string> request_urls;
  const auto on_event = [&](const Json& m) {
    const std::string method = m.value("method", "");
    const Json& p = m.contains("params") ? m["params"] : Json::object();
    if (method == "Runtime.exceptionThrown") {
      const Json& d = p["exceptionDetails"];
      std::string text =
          d.contains("exception") ? d["exception"].value("description", d.value("text", "")) : d.value("text", "");
      result.errors.push_back("JavaScript exception: " + text + " (line " + std::to_string(d.value("lineNumber", 0)) +
                              ")");
    } else if (method == "Runtime.consoleAPICalled") {
      const std::string type = p.value("type", "");
      if (type == "error" || type == "assert")
        result.errors.push_back("console." + type + ": " + console_text(p));
      else if (type == "warning")
        result.warnings.push_back("console.warn: " + console_text(p));
    } else if (method == "Log.entryAdded") {
      const Json& e = p["entry"];
      const std::string text =
          e.value("text", "") + (e.contains("url") ? " (" + short_url(e.value("url", "")) + ")" : "");
      if (e.value("level", "") == "error")
        result.errors.push_back("browser log: " + text);
      else if (e.value("level", "") == "warning")
        result.warnings.push_back("browser log: " + text);
    } else if (method == "Network.requestWillBeSent") {
      const std::string u = p["request"].value("url", "");
      request_urls[p.value("requestId", "")] = u;
      result.requests.push_back(short_url(u));
      if (!allowed_scheme(u)) result.errors.push_back("external request: " + short_url(u));
    } else if (method == "Network.loadingFailed") {
      const std::string u = request_urls[p.value("requestId", "")];
      const std::string text = "failed to load " + short_url(u) + ": " + p.value("errorText", "");
      if (p.value("canceled", false))
        result.warnings.push_back(text + " (canceled)");
      else
        result.errors.push_back(text);
    }
  };

  Session s(o, on_event);
  const Json target = s.call("Target.createTarget", {{"url", "about:blank"}});
  const std::string session =
      s.call("Target.attachToTarget", {{"targetId", target["targetId"]}, {"flatten", true}})["sessionId"]
          .get<std::string>();
  for (const char* domain : {"Runtime.enable", "Log.enable", "Network.enable", "Page.enable"})
    s.call(domain, Json::object(), session);
  const auto metrics = [&](int width, int height) {
    s.call("Emulation.setDeviceMetricsOverride",
           {{"width", width}, {"height", height}, {"deviceScaleFactor", 1}, {"mobile", false}}, session);
  };
  const auto settle = [&] {
    s.call("Runtime.evaluate",
           {{"expression", "new Promise(r => requestAnimationFrame(() => requestAnimationFrame(() => setTimeout(r, " +
                               std::to_string(kSettleMilliseconds) + "))))"},
            {"awaitPromise", true}},
           session);
  };
  const auto full_page = [&](int width, const std::string& path) {
    metrics(width, o.height);
    settle();
    const Json layout = s.call("Page.getLayoutMetrics", Json::object(), session);
    const Json& size = layout.contains("cssContentSize") ? layout["cssContentSize"] : layout["contentSize"];
    const int height = static_cast<int>(std::ceil(size["height"].get<double>()));
    metrics(width, std::max(height, o.height));
    settle();
    const Json shot = s.call("Page.captureScreenshot", {{"format", "png"}}, session);
    write_binary(path, base64_decode(shot["data"].get<std::string>()));
  };

  metrics(o.width, o.height);
  if (!init_script.empty()) s.call("Page.addScriptToEvaluateOnNewDocument", {{"source", init_script}}, session);
  s.call("Page.navigate", {{"url", url}}, session);
  s.wait_for(
      [&](const Json& m) {
        return m.value("method", "") == "Page.loadEventFired" && m.value("sessionId", "") == session;
      },
      "the load event of " + url);
  const Json probe = s.call(
      "Runtime.evaluate", {{"expression", probe_expression}, {"awaitPromise", true}, {"returnByValue", true}}, session);
  if (probe.contains("exceptionDetails"))
    result.errors.push_back("probe failed: " + probe["exceptionDetails"].dump());
  else
    result.probe = probe["result"].value("value", Json());

  if (!o.screenshot.empty()) full_page(o.width, o.screenshot);
  if (!o.print_screenshot.empty()) {
    s.call("Emulation.setEmulatedMedia", {{"media", "print"}}, session);
    full_page(kPrintContentWidth, o.print_screenshot);
    s.call("Emulation.setEmulatedMedia", {{"media", ""}}, session);
  }
  if (!o.pdf.empty()) {
    metrics(o.width, o.height);
    const Json pdf = s.call("Page.printToPDF", {{"printBackground", true}, {"preferCSSPageSize", true}}, session);
    write_binary(o.pdf, base64_decode(pdf["data"].get<std::string>()));
  }
  try {
    s.call("Browser.close");
  } catch (const std::exception&) {
    // The browser may close the pipe before it answers.
  }
  result.log = s.log();
  return result;
}

}  // namespace upanel::testing
