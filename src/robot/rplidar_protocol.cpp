#include "robot/rplidar_protocol.hpp"

#include <cmath>
#include <cstdio>

namespace botlab::rplidar {

std::vector<uint8_t> build_request(uint8_t cmd, const std::vector<uint8_t>& payload) {
  std::vector<uint8_t> out{kRequestSync, cmd};
  if (payload.empty()) return out;
  out.push_back(static_cast<uint8_t>(payload.size()));
  out.insert(out.end(), payload.begin(), payload.end());
  uint8_t x = 0;
  for (uint8_t b : out) x ^= b;
  out.push_back(x);
  return out;
}

std::vector<uint8_t> motor_pwm_request(uint16_t pwm) {
  return build_request(kCmdMotorPwm, {static_cast<uint8_t>(pwm & 0xFF), static_cast<uint8_t>(pwm >> 8)});
}

std::vector<uint8_t> express_scan_request() { return build_request(kCmdExpressScan, {0, 0, 0, 0, 0}); }

bool parse_descriptor(const uint8_t* b, Descriptor* out) {
  if (b[0] != kResponseSync1 || b[1] != kResponseSync2) return false;
  const uint32_t word = static_cast<uint32_t>(b[2]) | static_cast<uint32_t>(b[3]) << 8 |
                        static_cast<uint32_t>(b[4]) << 16 | static_cast<uint32_t>(b[5]) << 24;
  out->length = word & 0x3FFFFFFFu;
  out->send_mode = static_cast<uint8_t>(word >> 30);
  out->data_type = b[6];
  return true;
}

bool parse_info(const std::vector<uint8_t>& p, DeviceInfo* out) {
  if (p.size() != 20) return false;
  out->model = p[0];
  out->firmware_minor = p[1];
  out->firmware_major = p[2];
  out->hardware = p[3];
  out->serial_hex.clear();
  char hex[3];
  for (int i = 4; i < 20; ++i) {
    std::snprintf(hex, sizeof hex, "%02X", p[i]);
    out->serial_hex += hex;
  }
  return true;
}

bool parse_health(const std::vector<uint8_t>& p, Health* out) {
  if (p.size() != 3 || p[0] > 2) return false;
  out->status = static_cast<HealthStatus>(p[0]);
  out->error_code = static_cast<uint16_t>(p[1] | p[2] << 8);
  return true;
}

std::string health_name(HealthStatus s) {
  switch (s) {
    case HealthStatus::kGood: return "good";
    case HealthStatus::kWarning: return "warning";
    case HealthStatus::kError: return "error";
  }
  return "unknown";
}

bool ResponseReader::feed(const uint8_t* data, std::size_t n, std::size_t* consumed) {
  std::size_t i = 0;
  while (i < n && !complete_) {
    if (!have_desc_) {
      const uint8_t b = data[i++];
      head_.push_back(b);
      if (head_.size() == 1 && b != kResponseSync1) {
        head_.clear();
        ++skipped_;
      } else if (head_.size() == 2 && b != kResponseSync2) {
        ++skipped_;  // the first byte was not a descriptor's; this one may begin one
        head_.clear();
        if (b == kResponseSync1) head_.push_back(b); else ++skipped_;
      } else if (head_.size() == kDescriptorBytes) {
        parse_descriptor(head_.data(), &desc_);
        have_desc_ = true;
        complete_ = desc_.send_mode != 0 || desc_.length == 0;
      }
    } else {
      const std::size_t take = std::min<std::size_t>(desc_.length - payload_.size(), n - i);
      payload_.insert(payload_.end(), data + i, data + i + take);
      i += take;
      complete_ = payload_.size() == desc_.length;
    }
  }
  if (consumed) *consumed = i;
  return complete_;
}

double byte_time_us_for_baud(int baud) { return baud > 0 ? 1e7 / baud : 0.0; }

namespace {
constexpr double kWrapBackDeg = 180.0;
int scan_angle_q6(const uint8_t* g) { return (g[1] >> 1) | (g[2] << 7); }
}  // namespace

bool ScanDecoder::group_ok(const uint8_t* g) const {
  const bool s = g[0] & 1, not_s = (g[0] >> 1) & 1;
  return s != not_s && (g[1] & 1) == 1 && scan_angle_q6(g) < kAngleQ6FullTurn;
}

bool ScanDecoder::step_ok(int prev_q6, int cur_q6) const {
  const int d = ((cur_q6 - prev_q6) % kAngleQ6FullTurn + kAngleQ6FullTurn) % kAngleQ6FullTurn;
  return d <= p_.max_step_deg * 64 || d >= kAngleQ6FullTurn - p_.max_back_deg * 64;
}

int ScanDecoder::feed(const uint8_t* data, std::size_t n, const ChunkTiming& timing, std::vector<Sample>* out) {
  for (std::size_t i = 0; i < n; ++i) {
    buf_.push_back(data[i]);
    times_.push_back(timing.byte_time(i, n));
  }
  int new_errors = 0;
  std::size_t pos = 0;
  const std::size_t lock_bytes = kScanSampleBytes * static_cast<std::size_t>(std::max(1, p_.lock_samples));
  while (buf_.size() - pos >= kScanSampleBytes) {
    const uint8_t* g = buf_.data() + pos;
    if (locked_) {
      const int q6 = scan_angle_q6(g);
      if (group_ok(g) && (!have_prev_ || step_ok(prev_q6_, q6))) {
        Sample s;
        s.angle_deg = q6 / 64.0;
        s.distance_mm = (g[3] | g[4] << 8) / 4.0;
        s.quality = g[0] >> 2;
        s.start = g[0] & 1;
        s.gap_before = gap_;
        s.time_us = times_[pos + kScanSampleBytes - 1];
        gap_ = false;
        out->push_back(s);
        ++stats_.samples;
        prev_q6_ = q6;
        have_prev_ = true;
        pos += kScanSampleBytes;
        continue;
      }
      locked_ = false;
      have_prev_ = false;
      gap_ = true;
      ++stats_.errors;
      ++new_errors;
    }
    if (buf_.size() - pos < lock_bytes) break;  // wait for enough bytes to confirm an alignment
    bool ok = true;
    for (std::size_t k = 0; ok && k + kScanSampleBytes <= lock_bytes; k += kScanSampleBytes) {
      ok = group_ok(g + k) && (k == 0 || step_ok(scan_angle_q6(g + k - kScanSampleBytes), scan_angle_q6(g + k)));
    }
    if (ok) {
      locked_ = true;
    } else {
      ++pos;
      ++stats_.skipped_bytes;
      if (!gap_ && stats_.samples > 0) {  // lost alignment while unlocked after having had it
        gap_ = true;
      }
    }
  }
  buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(pos));
  times_.erase(times_.begin(), times_.begin() + static_cast<std::ptrdiff_t>(pos));
  return new_errors;
}

bool ExpressDecoder::capsule_ok(const uint8_t* c) {
  if ((c[0] >> 4) != 0xA || (c[1] >> 4) != 0x5) return false;
  uint8_t x = 0;
  for (std::size_t i = 2; i < kExpressCapsuleBytes; ++i) x ^= c[i];
  return x == ((c[0] & 0x0F) | (c[1] & 0x0F) << 4);
}

ExpressDecoder::Capsule ExpressDecoder::parse_capsule(const uint8_t* c, int64_t time_us) {
  Capsule cap;
  const int word = c[2] | c[3] << 8;
  cap.start_q6 = word & 0x7FFF;
  cap.start_flag = (word >> 15) & 1;
  cap.time_us = time_us;
  for (int k = 0; k < 16; ++k) {
    const uint8_t* cab = c + 4 + 5 * k;
    const int d1 = cab[0] | cab[1] << 8, d2 = cab[2] | cab[3] << 8;
    // 6-bit two's-complement angle offsets in q3 degrees: low nibble of the fifth byte + distance bits 1:0.
    int o1 = (cab[4] & 0x0F) | (d1 & 0x3) << 4;
    int o2 = (cab[4] >> 4) | (d2 & 0x3) << 4;
    if (o1 & 0x20) o1 -= 64;
    if (o2 & 0x20) o2 -= 64;
    cap.distance_mm[2 * k] = static_cast<uint16_t>(d1 >> 2);
    cap.distance_mm[2 * k + 1] = static_cast<uint16_t>(d2 >> 2);
    cap.dtheta_q3[2 * k] = o1;
    cap.dtheta_q3[2 * k + 1] = o2;
  }
  return cap;
}

void ExpressDecoder::emit(const Capsule& cur, const Capsule& next, std::vector<Sample>* out) {
  int diff = next.start_q6 - cur.start_q6;  // AngleDiff: the next capsule may have wrapped past 360
  if (diff < 0) diff += kAngleQ6FullTurn;
  const double span_us = static_cast<double>(next.time_us - cur.time_us);
  for (int k = 0; k < kExpressSamplesPerCapsule; ++k) {
    double a = std::fmod((cur.start_q6 + diff * k / 32.0 - 8.0 * cur.dtheta_q3[k]) / 64.0, 360.0);
    if (a < 0) a += 360.0;
    Sample s;
    s.angle_deg = a;
    s.distance_mm = cur.distance_mm[k];
    s.quality = cur.distance_mm[k] > 0 ? 1 : 0;  // express capsules carry no quality
    // A new turn where the angle falls (by more than half a turn: offsets make it jitter near 0). The S
    // flag marks the stream's first capsule, which begins wherever the motor was: not a revolution.
    s.start = have_angle_ && a + kWrapBackDeg < last_angle_;
    s.gap_before = gap_ && k == 0;
    // The capsule arrives as its last sample is measured: sample k lies (31 - k) / 32 of a capsule earlier.
    s.time_us = cur.time_us - static_cast<int64_t>(std::llround(span_us * (31 - k) / 32.0));
    out->push_back(s);
    ++stats_.samples;
    last_angle_ = a;
    have_angle_ = true;
  }
  gap_ = false;
}

int ExpressDecoder::feed(const uint8_t* data, std::size_t n, const ChunkTiming& timing, std::vector<Sample>* out) {
  for (std::size_t i = 0; i < n; ++i) {
    buf_.push_back(data[i]);
    times_.push_back(timing.byte_time(i, n));
  }
  int new_errors = 0;
  std::size_t pos = 0;
  while (buf_.size() - pos >= kExpressCapsuleBytes) {
    const uint8_t* c = buf_.data() + pos;
    if (capsule_ok(c)) {
      const Capsule cap = parse_capsule(c, times_[pos + kExpressCapsuleBytes - 1]);
      if (prev_) emit(*prev_, cap, out);
      prev_ = cap;
      in_error_ = false;
      pos += kExpressCapsuleBytes;
      continue;
    }
    if (!in_error_) {
      ++stats_.errors;
      ++new_errors;
      in_error_ = true;
      gap_ = true;
      prev_.reset();  // its angles need the next capsule, which is the one lost
    }
    ++pos;
    ++stats_.skipped_bytes;
  }
  buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(pos));
  times_.erase(times_.begin(), times_.begin() + static_cast<std::ptrdiff_t>(pos));
  return new_errors;
}

std::optional<Revolution> RevolutionAssembler::push(const Sample& s) {
  std::optional<Revolution> done;
  if (s.gap_before) corrupt_ = true;
  // The angle wrapping is a revolution's start only when the flagged sample may have been lost (the
  // decoder's flag is the truth otherwise: express angles jitter back and forth around 0).
  const bool wrapped = s.gap_before && have_last_ && s.angle_deg + p_.wrap_back_deg < last_angle_;
  last_angle_ = s.angle_deg;
  have_last_ = true;
  if (s.start || wrapped) {
    if (started_ && !cur_.beams.empty()) {
      if (corrupt_ || cur_.beams.size() < p_.min_beams) {
        ++stats_.dropped_corrupt;
      } else {
        ++stats_.published;
        done = std::move(cur_);
      }
    } else if (!cur_.beams.empty()) {
      ++stats_.dropped_partial;
    }
    cur_ = Revolution{};
    // Begun by a wrap right after lost bytes: its own first samples may be what was lost.
    corrupt_ = s.gap_before && !s.start;
    started_ = true;
  }
  Beam b;
  b.angle_rad = s.angle_deg * M_PI / 180.0;
  b.range_m = s.distance_mm * 1e-3;
  b.quality = s.quality;
  b.time_us = cur_.beams.empty() ? s.time_us : std::max(s.time_us, cur_.beams.back().time_us);
  cur_.beams.push_back(b);
  return done;
}

void RevolutionAssembler::restart() {
  if (!cur_.beams.empty()) ++(started_ ? stats_.dropped_corrupt : stats_.dropped_partial);
  cur_ = Revolution{};
  started_ = false;
  corrupt_ = false;
  have_last_ = false;
}

}  // namespace botlab::rplidar
