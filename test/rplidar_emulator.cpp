#include "rplidar_emulator.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace rplidar_emu {

namespace {
// Protocol constants, as the protocol document lists them.
constexpr uint8_t kSync = 0xA5, kReplySync2 = 0x5A;
constexpr uint8_t kStop = 0x25, kReset = 0x40, kScan = 0x20, kForceScan = 0x21, kExpress = 0x82,
                  kGetInfo = 0x50, kGetHealth = 0x52, kGetSampleRate = 0x59, kMotorPwm = 0xF0;
constexpr int kFullTurnQ6 = 360 * 64;
constexpr int kCapsuleSamples = 32;
constexpr double kMaxPollS = 0.02;
constexpr int kMaxWriteWaitMs = 3000;

int wrap_q6(long v) { return static_cast<int>(((v % kFullTurnQ6) + kFullTurnQ6) % kFullTurnQ6); }
double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }
}  // namespace

Emulator::Emulator(EmulatorConfig config, std::vector<EmuRevolution> revolutions)
    : cfg_(std::move(config)), revs_(std::move(revolutions)) {
  double t = 0;
  for (const auto& r : revs_) {
    if (r.start_s >= 0) t = r.start_s;
    rev_start_s_.push_back(t);
    t += r.period_s;
  }
}

Emulator::~Emulator() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
  std::lock_guard<std::mutex> lock(mu_);
  close_pty();
}

bool Emulator::open_pty(std::string* error) {
  termios raw{};
  ::cfmakeraw(&raw);
  char name[256] = {};
  if (::openpty(&master_, &slave_, name, &raw, nullptr) != 0) {
    if (error) *error = std::string("openpty: ") + std::strerror(errno);
    return false;
  }
  ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
  ::fcntl(master_, F_SETFD, FD_CLOEXEC);
  ::fcntl(slave_, F_SETFD, FD_CLOEXEC);
  slave_name_ = name;
  const std::string tmp = cfg_.link_path + ".new";
  ::unlink(tmp.c_str());
  if (::symlink(slave_name_.c_str(), tmp.c_str()) != 0 || ::rename(tmp.c_str(), cfg_.link_path.c_str()) != 0) {
    if (error) *error = "symlink " + cfg_.link_path + ": " + std::strerror(errno);
    close_pty();
    return false;
  }
  in_.clear();
  return true;
}

void Emulator::close_pty() {
  if (master_ >= 0) ::close(master_);
  if (slave_ >= 0) ::close(slave_);
  master_ = slave_ = -1;
  if (!cfg_.link_path.empty()) ::unlink(cfg_.link_path.c_str());
  scanning_ = false;
}

bool Emulator::start(std::string* error) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (!open_pty(error)) return false;
  }
  running_ = true;
  thread_ = std::thread([this] { run(); });
  return true;
}

void Emulator::unplug() {
  std::lock_guard<std::mutex> lock(mu_);
  close_pty();
}

bool Emulator::plug(std::string* error) {
  std::lock_guard<std::mutex> lock(mu_);
  return master_ >= 0 || open_pty(error);
}

void Emulator::set_health(uint8_t status, uint16_t code) {
  std::lock_guard<std::mutex> lock(mu_);
  health_ = status;
  health_code_ = code;
  if (status == 2) scanning_ = false;
}

void Emulator::set_origin(Clock::time_point origin) {
  std::lock_guard<std::mutex> lock(mu_);
  cfg_.origin = origin;
}

void Emulator::inject(Fault f) {
  std::lock_guard<std::mutex> lock(mu_);
  (f == Fault::kStrayByte ? pending_faults_stray_ : pending_faults_check_)++;
}

int Emulator::commands(uint8_t cmd) const {
  std::lock_guard<std::mutex> lock(mu_);
  int n = 0;
  for (uint8_t c : cmd_log_) n += c == cmd;
  return n;
}

std::vector<uint8_t> Emulator::command_log() const {
  std::lock_guard<std::mutex> lock(mu_);
  return cmd_log_;
}

std::vector<SentRevolution> Emulator::sent() const {
  std::lock_guard<std::mutex> lock(mu_);
  return sent_;
}

std::string Emulator::slave_path() const {
  std::lock_guard<std::mutex> lock(mu_);
  return slave_name_;
}

void Emulator::run() {
  uint8_t buf[1024];
  while (running_) {
    int fd;
    double timeout_s = kMaxPollS;
    {
      std::lock_guard<std::mutex> lock(mu_);
      fd = master_;
      if (scanning_ && !revs_.empty()) {
        // Wake for the next sample that falls due (the cursor's sample, not yet taken).
        const double to_next = seconds(peek_due() - Clock::now());
        timeout_s = std::max(0.0, std::min(kMaxPollS, to_next));
      }
    }
    if (fd < 0) {
      std::this_thread::sleep_for(std::chrono::duration<double>(timeout_s));
      continue;
    }
    pollfd p{fd, POLLIN, 0};
    const timespec ts{0, static_cast<long>(timeout_s * 1e9)};
    const int r = ::ppoll(&p, 1, &ts, nullptr);
    std::lock_guard<std::mutex> lock(mu_);
    if (fd != master_) continue;  // unplugged (or replaced) meanwhile
    if (r > 0 && (p.revents & POLLIN)) {
      const ssize_t n = ::read(master_, buf, sizeof buf);
      if (n > 0) handle_bytes(buf, static_cast<std::size_t>(n));
    }
    stream_due();
  }
}

void Emulator::handle_bytes(const uint8_t* data, std::size_t n) {
  in_.insert(in_.end(), data, data + n);
  while (!in_.empty()) {
    if (in_[0] != kSync) {
      in_.erase(in_.begin());
      continue;
    }
    if (in_.size() < 2) return;
    const uint8_t cmd = in_[1];
    std::vector<uint8_t> payload;
    std::size_t used = 2;
    if (cmd & 0x80) {  // size, payload, checksum
      if (in_.size() < 3) return;
      const std::size_t size = in_[2];
      if (in_.size() < 3 + size + 1) return;
      uint8_t x = 0;
      for (std::size_t i = 0; i < 3 + size; ++i) x ^= in_[i];
      if (x != in_[3 + size]) {  // a broken request is ignored, as the device does
        in_.erase(in_.begin());
        continue;
      }
      payload.assign(in_.begin() + 3, in_.begin() + 3 + static_cast<std::ptrdiff_t>(size));
      used = 4 + size;
    }
    in_.erase(in_.begin(), in_.begin() + static_cast<std::ptrdiff_t>(used));
    cmd_log_.push_back(cmd);
    handle_request(cmd, payload);
  }
}

void Emulator::reply(uint8_t type, uint32_t length, bool multiple, const std::vector<uint8_t>& payload) {
  const uint32_t word = (length & 0x3FFFFFFFu) | (multiple ? 1u << 30 : 0u);
  std::vector<uint8_t> b = {kSync, kReplySync2, static_cast<uint8_t>(word), static_cast<uint8_t>(word >> 8),
                            static_cast<uint8_t>(word >> 16), static_cast<uint8_t>(word >> 24), type};
  b.insert(b.end(), payload.begin(), payload.end());
  write_bytes(b);
}

void Emulator::write_bytes(const std::vector<uint8_t>& b) {
  // A serial line loses nothing while the host's kernel reads it, however busy the host is; a pty's
  // reader can stall on a loaded machine, so wait for room (a bounded time). Nobody reading for that
  // long (no driver on the port): the line overruns and bytes are dropped until there is room again.
  std::size_t done = 0;
  while (master_ >= 0 && done < b.size()) {
    const ssize_t w = ::write(master_, b.data() + done, b.size() - done);
    if (w > 0) {
      done += static_cast<std::size_t>(w);
      overrun_ = false;
      continue;
    }
    if (w < 0 && errno != EAGAIN && errno != EINTR) break;
    if (overrun_) break;
    pollfd p{master_, POLLOUT, 0};
    if (::poll(&p, 1, kMaxWriteWaitMs) <= 0) {
      overrun_ = true;
      break;
    }
  }
}

void Emulator::handle_request(uint8_t cmd, const std::vector<uint8_t>&) {
  const bool express_ok =
      (cfg_.model >> 4) >= 2 || cfg_.firmware_major > 1 || (cfg_.firmware_major == 1 && cfg_.firmware_minor >= 17);
  switch (cmd) {
    case kStop:
      scanning_ = false;
      break;
    case kReset: {
      scanning_ = false;
      char banner[128];
      std::snprintf(banner, sizeof banner, "RP LIDAR System.\r\nFirmware Ver %d.%02d - rtm, HW Ver %d\r\nModel: %02X\r\n",
                    cfg_.firmware_major, cfg_.firmware_minor, cfg_.hardware, cfg_.model);
      write_bytes(std::vector<uint8_t>(banner, banner + std::strlen(banner)));
      break;
    }
    case kGetHealth:
      reply(0x06, 3, false, {health_, static_cast<uint8_t>(health_code_), static_cast<uint8_t>(health_code_ >> 8)});
      break;
    case kGetInfo: {
      std::vector<uint8_t> p = {cfg_.model, cfg_.firmware_minor, cfg_.firmware_major, cfg_.hardware};
      for (int i = 0; i < 16; ++i) p.push_back(static_cast<uint8_t>(0xE0 + i));
      reply(0x04, 20, false, p);
      break;
    }
    case kGetSampleRate:
      reply(0x15, 4, false, {0xF4, 0x01, 0xFA, 0x00});  // 500 us standard, 250 us express
      break;
    case kScan:
    case kForceScan:
      if (health_ == 2) break;  // in protection stop: no measurements
      reply(0x81, 5, true, {});
      begin_stream(false);
      break;
    case kExpress:
      if (!express_ok || health_ == 2) break;  // an older firmware does not know the command
      reply(0x82, 84, true, {});
      begin_stream(true);
      break;
    case kMotorPwm:
    default:
      break;
  }
}

Clock::time_point Emulator::due_of(long cycle, int rev, int beam) const {
  const EmuRevolution& r = revs_[static_cast<std::size_t>(rev)];
  const double cycle_s = rev_start_s_.back() + revs_.back().period_s;
  const double n = static_cast<double>(std::max<std::size_t>(1, r.beams.size()));
  const double t = static_cast<double>(cycle) * cycle_s + rev_start_s_[static_cast<std::size_t>(rev)] +
                   r.period_s * beam / n;
  return cfg_.origin + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t));
}

Clock::time_point Emulator::peek_due() const {
  if (exhausted_) return Clock::time_point::max();
  return due_of(cycle_, rev_, beam_);
}

void Emulator::advance() {
  if (++beam_ < static_cast<int>(revs_[static_cast<std::size_t>(rev_)].beams.size())) return;
  beam_ = 0;
  if (++rev_ < static_cast<int>(revs_.size())) return;
  rev_ = 0;
  ++cycle_;
  if (!cfg_.loop) exhausted_ = true;
}

void Emulator::begin_stream(bool express) {
  scanning_ = !revs_.empty();
  express_ = express;
  first_capsule_ = true;
  close_at_next_capsule_ = false;
  pending_.clear();
  rev_faulted_ = false;
  fault_beam_ = -1;
  if (revs_.empty()) return;
  // The motor has been turning: the stream begins with whatever sample is due next.
  const auto now = Clock::now();
  const double cycle_s = rev_start_s_.back() + revs_.back().period_s;
  cycle_ = cfg_.loop && now > cfg_.origin ? static_cast<long>(seconds(now - cfg_.origin) / cycle_s) : 0;
  rev_ = beam_ = 0;
  exhausted_ = false;
  while (!exhausted_ && peek_due() < now) advance();
}

Emulator::StreamSample Emulator::take() {
  const EmuRevolution& r = revs_[static_cast<std::size_t>(rev_)];
  if (beam_ == 0) {  // a revolution begins: it carries the next injected fault, if any
    rev_faulted_ = false;
    fault_beam_ = -1;
    if (pending_faults_stray_ + pending_faults_check_ > 0) {
      fault_kind_ = pending_faults_stray_ > 0 ? Fault::kStrayByte : Fault::kBadCheck;
      (pending_faults_stray_ > 0 ? pending_faults_stray_ : pending_faults_check_)--;
      rev_faulted_ = true;
      fault_beam_ = static_cast<int>(r.beams.size() / 2);
    }
  }
  StreamSample s;
  s.angle_deg = r.beams[static_cast<std::size_t>(beam_)].angle_deg;
  s.range_mm = r.beams[static_cast<std::size_t>(beam_)].range_mm;
  s.start = beam_ == 0;
  s.rev = rev_;
  s.last_of_rev = beam_ + 1 == static_cast<int>(r.beams.size());
  s.fault_here = beam_ == fault_beam_;
  s.faulted_rev = rev_faulted_;
  s.due = peek_due();
  advance();
  return s;
}

std::vector<uint8_t> Emulator::encode_standard(const StreamSample& s) {
  const int q6 = wrap_q6(std::lround(s.angle_deg * 64.0));
  const long d = std::min(65535L, std::max(0L, std::lround(s.range_mm * 4.0)));
  const uint8_t quality = d > 0 ? 47 : 0;
  std::vector<uint8_t> b = {static_cast<uint8_t>(quality << 2 | (s.start ? 0x01 : 0x02)),
                            static_cast<uint8_t>((q6 & 0x7F) << 1 | 1), static_cast<uint8_t>(q6 >> 7),
                            static_cast<uint8_t>(d & 0xFF), static_cast<uint8_t>(d >> 8)};
  if (s.fault_here && fault_kind_ == Fault::kBadCheck) b[1] &= 0xFE;
  if (s.fault_here && fault_kind_ == Fault::kStrayByte) b.insert(b.begin(), 0x3C);
  return b;
}

std::vector<uint8_t> Emulator::encode_capsule(const std::vector<StreamSample>& g, double next_start_deg) {
  std::vector<uint8_t> c(84, 0);
  const int w0 = wrap_q6(std::lround(g[0].angle_deg * 64.0));
  const int w1 = wrap_q6(std::lround(next_start_deg * 64.0));
  const int diff = wrap_q6(w1 - w0);
  const int word = w0 | (first_capsule_ ? 0x8000 : 0);
  c[2] = static_cast<uint8_t>(word);
  c[3] = static_cast<uint8_t>(word >> 8);
  bool fault = false;
  for (int k = 0; k < kCapsuleSamples; k += 2) {
    int off[2], dist[2];
    for (int j = 0; j < 2; ++j) {
      const StreamSample& s = g[static_cast<std::size_t>(k + j)];
      fault = fault || s.fault_here;
      // The angle the host computes before the offset (start + diff * k / 32): the offset is the rest, in
      // q3 degrees (6 bits with sign).
      double e = (w0 + diff * (k + j) / 32.0) / 64.0 - s.angle_deg;
      e = std::remainder(e, 360.0);
      off[j] = static_cast<int>(std::max(-32L, std::min(31L, std::lround(e * 8.0))));
      // Round so the host's angle stays on the true angle's side of 0 degrees: the host cuts
      // revolutions where the angle wraps, and a beam at 0.0 must not come out as 359.95.
      auto host = [&] { return std::fmod((w0 + diff * (k + j) / 32.0) / 64.0 - off[j] / 8.0 + 720.0, 360.0); };
      while (s.angle_deg < 180.0 && host() >= 180.0 && off[j] > -32) --off[j];
      while (s.angle_deg >= 180.0 && host() < 180.0 && off[j] < 31) ++off[j];
      dist[j] = static_cast<int>(std::min(16383L, std::max(0L, std::lround(s.range_mm))));
    }
    const int d1 = dist[0] << 2 | ((off[0] & 0x3F) >> 4), d2 = dist[1] << 2 | ((off[1] & 0x3F) >> 4);
    uint8_t* cab = &c[4 + 5 * (k / 2)];
    cab[0] = static_cast<uint8_t>(d1);
    cab[1] = static_cast<uint8_t>(d1 >> 8);
    cab[2] = static_cast<uint8_t>(d2);
    cab[3] = static_cast<uint8_t>(d2 >> 8);
    cab[4] = static_cast<uint8_t>((off[0] & 0x0F) | (off[1] & 0x0F) << 4);
  }
  uint8_t x = 0;
  for (std::size_t i = 2; i < c.size(); ++i) x ^= c[i];
  c[0] = static_cast<uint8_t>(0xA0 | (x & 0x0F));
  c[1] = static_cast<uint8_t>(0x50 | (x >> 4));
  first_capsule_ = false;
  if (fault && fault_kind_ == Fault::kBadCheck) c[40] ^= 0x04;  // after the checksum: it no longer matches
  if (fault && fault_kind_ == Fault::kStrayByte) c.insert(c.begin(), 0x3C);
  return c;
}

void Emulator::note_sent(const StreamSample& s) {
  if (!s.last_of_rev) return;
  SentRevolution r;
  r.index = s.rev;
  r.express = express_;
  r.faulted = s.faulted_rev;
  r.last_byte = Clock::now();
  sent_.push_back(r);
}

void Emulator::close_open_revolutions() {
  const auto now = Clock::now();
  for (auto it = sent_.rbegin(); it != sent_.rend() && it->closed == Clock::time_point{}; ++it) it->closed = now;
}

void Emulator::stream_due() {
  if (!scanning_ || master_ < 0) return;
  const auto now = Clock::now();
  std::vector<uint8_t> out;
  while (scanning_ && !exhausted_ && peek_due() <= now) {
    const StreamSample s = take();
    if (!express_) {
      const auto b = encode_standard(s);
      out.insert(out.end(), b.begin(), b.end());
      if (s.last_of_rev || s.start) {  // write now, so the revolution's byte times are exact
        write_bytes(out);
        out.clear();
        if (s.start) close_open_revolutions();
        note_sent(s);
      }
      continue;
    }
    pending_.push_back(s);
    if (pending_.size() < static_cast<std::size_t>(kCapsuleSamples)) continue;
    // A capsule's angles are relative to the next one's start: the sample after it (not yet due).
    const double next = exhausted_ ? pending_.back().angle_deg
                                   : revs_[static_cast<std::size_t>(rev_)].beams[static_cast<std::size_t>(beam_)].angle_deg;
    const auto c = encode_capsule(pending_, next);
    out.insert(out.end(), c.begin(), c.end());
    write_bytes(out);
    out.clear();
    if (close_at_next_capsule_) close_open_revolutions();
    close_at_next_capsule_ = false;
    for (const auto& p : pending_) {
      note_sent(p);
      close_at_next_capsule_ = close_at_next_capsule_ || p.start;
    }
    pending_.clear();
  }
  if (!out.empty()) write_bytes(out);
}

}  // namespace rplidar_emu
