#pragma once
// Slamtec RPLIDAR serial protocol (A1/A2, "Interface Protocol and Application Notes"): request packets,
// response descriptors, the standard SCAN sample stream and EXPRESS_SCAN capsules, and the assembly of
// revolutions. Pure: bytes and arrival times in, values out (no file descriptors, no clock).
#include <cstddef>
#include <algorithm>
#include <climits>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace botlab::rplidar {

// Request commands (protocol section "Request packets' format"). Those >= 0x80 carry a payload.
enum Command : uint8_t {
  kCmdStop = 0x25,
  kCmdReset = 0x40,
  kCmdScan = 0x20,
  kCmdExpressScan = 0x82,
  kCmdForceScan = 0x21,
  kCmdGetInfo = 0x50,
  kCmdGetHealth = 0x52,
  kCmdGetSampleRate = 0x59,
  kCmdMotorPwm = 0xF0,  // A2 and later: motor speed by PWM (payload uint16 LE)
};

// Response data types in the descriptor.
enum DataType : uint8_t {
  kTypeScan = 0x81,
  kTypeExpressScan = 0x82,
  kTypeInfo = 0x04,
  kTypeHealth = 0x06,
  kTypeSampleRate = 0x15,
};

inline constexpr uint8_t kRequestSync = 0xA5;
inline constexpr uint8_t kResponseSync1 = 0xA5, kResponseSync2 = 0x5A;
inline constexpr std::size_t kDescriptorBytes = 7;
inline constexpr std::size_t kScanSampleBytes = 5;
inline constexpr std::size_t kExpressCapsuleBytes = 84;
inline constexpr int kExpressSamplesPerCapsule = 32;
inline constexpr int kAngleQ6FullTurn = 360 * 64;
inline constexpr uint16_t kDefaultMotorPwm = 660;  // the A2's nominal speed (protocol: MOTOR_PWM 0..1023)

// A5 cmd, or A5 cmd size payload checksum (XOR of every byte before it) when there is a payload.
std::vector<uint8_t> build_request(uint8_t cmd, const std::vector<uint8_t>& payload = {});
std::vector<uint8_t> motor_pwm_request(uint16_t pwm);
std::vector<uint8_t> express_scan_request();  // working mode 0 (legacy express capsules)

struct Descriptor {
  uint32_t length = 0;    // bytes of one response (30 bits)
  uint8_t send_mode = 0;  // 0 single response, 1 multiple (a stream)
  uint8_t data_type = 0;
};

struct DeviceInfo {
  uint8_t model = 0;
  uint8_t firmware_minor = 0, firmware_major = 0;
  uint8_t hardware = 0;
  std::string serial_hex;  // 16 bytes as 32 hex digits
  int model_series() const { return model >> 4; }  // 1 = A1, 2 = A2, 3 = A3
  // EXPRESS_SCAN came with A1 firmware 1.17 (protocol revision notes); A2 and later have it.
  bool supports_express() const {
    return model_series() >= 2 || firmware_major > 1 || (firmware_major == 1 && firmware_minor >= 17);
  }
  // The A1's motor runs from the USB adapter's DTR line; A2 and later take MOTOR_PWM.
  bool motor_by_pwm() const { return model_series() >= 2; }
};

enum class HealthStatus : uint8_t { kGood = 0, kWarning = 1, kError = 2 };
struct Health {
  HealthStatus status = HealthStatus::kGood;
  uint16_t error_code = 0;
};

bool parse_descriptor(const uint8_t* bytes, Descriptor* out);  // bytes[0..6]
bool parse_info(const std::vector<uint8_t>& payload, DeviceInfo* out);      // 20 bytes
bool parse_health(const std::vector<uint8_t>& payload, Health* out);        // 3 bytes, status 0..2
std::string health_name(HealthStatus s);

// Collects one response: skips bytes until a descriptor (counted in skipped_bytes), then takes its
// payload. A single-mode response completes with its payload; a multiple-mode one completes at the
// descriptor (the stream that follows belongs to a scan decoder, `leftover` holds bytes already read).
class ResponseReader {
 public:
  // Returns true when a response is complete; *consumed says how many of the n bytes were used.
  bool feed(const uint8_t* data, std::size_t n, std::size_t* consumed);
  bool complete() const { return complete_; }
  const Descriptor& descriptor() const { return desc_; }
  const std::vector<uint8_t>& payload() const { return payload_; }
  std::size_t skipped_bytes() const { return skipped_; }
  void reset() { *this = ResponseReader(); }

 private:
  std::vector<uint8_t> head_;
  std::vector<uint8_t> payload_;
  Descriptor desc_;
  bool have_desc_ = false, complete_ = false;
  std::size_t skipped_ = 0;
};

// One measurement.
struct Sample {
  double angle_deg = 0.0;  // clockwise from the device's front, [0, 360)
  double distance_mm = 0.0;  // 0 = no return
  uint8_t quality = 0;
  bool start = false;  // first sample of a new revolution (the S flag; in express mode the angle wrap)
  bool gap_before = false;  // the decoder lost alignment just before this sample: samples are missing
  int64_t time_us = 0;
};

// When each byte of a chunk arrived: the read returned at chunk_time_us with n bytes, which came in at
// the line rate, so byte i arrived (n - 1 - i) byte times earlier (10 bits a byte: 8N1).
// Never before not_before_us (the previous chunk's time): a burst after a stall of the reader came
// faster than the line rate, and must not be dated back before bytes that were already read.
struct ChunkTiming {
  int64_t chunk_time_us = 0;
  double byte_time_us = 0.0;
  int64_t not_before_us = INT64_MIN;
  int64_t byte_time(std::size_t i, std::size_t n) const {
    return std::max(not_before_us,
                    chunk_time_us - static_cast<int64_t>(byte_time_us * static_cast<double>(n - 1 - i) + 0.5));
  }
};
double byte_time_us_for_baud(int baud);

struct DecoderStats {
  int64_t samples = 0;
  int64_t errors = 0;          // sync / check / checksum failures (one per lost alignment)
  int64_t skipped_bytes = 0;   // bytes dropped while resynchronising
};

// The standard SCAN stream: 5-byte samples (quality<<2 | !S<<1 | S; angle_q6<<1 | C; distance_q2 LE).
// The check bits are weak (a misaligned group passes a quarter of the time), so a sample is accepted
// only when its angle also follows the previous one, and after an error only where the next
// kLockSamples groups all pass.
class ScanDecoder {
 public:
  struct Params {
    double max_step_deg = 30.0;   // largest forward angle step between consecutive samples
    double max_back_deg = 2.0;    // jitter allowed backwards
    int lock_samples = 3;         // consecutive good groups needed to (re)acquire alignment
  };
  ScanDecoder() : ScanDecoder(Params{}) {}
  explicit ScanDecoder(const Params& p) : p_(p) {}
  // Appends decoded samples to *out. Returns the number of new errors (alignment lost) in these bytes.
  int feed(const uint8_t* data, std::size_t n, const ChunkTiming& timing, std::vector<Sample>* out);
  const DecoderStats& stats() const { return stats_; }

 private:
  bool group_ok(const uint8_t* g) const;
  bool step_ok(int prev_q6, int cur_q6) const;
  Params p_;
  std::vector<uint8_t> buf_;
  std::vector<int64_t> times_;
  bool locked_ = false;
  bool have_prev_ = false;
  bool gap_ = false;  // the next sample follows lost bytes
  int prev_q6_ = 0;
  DecoderStats stats_;
};

// EXPRESS_SCAN capsules (84 bytes: sync nibbles 0xA/0x5 with the checksum's nibbles, start_angle_q6 |
// S<<15, 16 cabins of two samples). A capsule's angles need the next capsule's start angle, so its 32
// samples come out when the next arrives; their times spread between the two capsules' arrivals.
// Revolutions start where the angle falls back by more than half a turn (S marks only the first capsule).
class ExpressDecoder {
 public:
  int feed(const uint8_t* data, std::size_t n, const ChunkTiming& timing, std::vector<Sample>* out);
  const DecoderStats& stats() const { return stats_; }

 private:
  struct Capsule {
    int start_q6 = 0;
    bool start_flag = false;
    uint16_t distance_mm[kExpressSamplesPerCapsule] = {};
    int dtheta_q3[kExpressSamplesPerCapsule] = {};
    int64_t time_us = 0;
  };
  static bool capsule_ok(const uint8_t* c);
  static Capsule parse_capsule(const uint8_t* c, int64_t time_us);
  void emit(const Capsule& cur, const Capsule& next, std::vector<Sample>* out);
  std::vector<uint8_t> buf_;
  std::vector<int64_t> times_;
  std::optional<Capsule> prev_;
  bool have_angle_ = false;
  double last_angle_ = 0.0;
  bool in_error_ = false;
  bool gap_ = false;
  DecoderStats stats_;
};

struct Beam {
  double angle_rad = 0.0;  // clockwise
  double range_m = 0.0;    // 0 = no return
  uint8_t quality = 0;
  int64_t time_us = 0;
};
struct Revolution {
  std::vector<Beam> beams;
};

struct RevolutionStats {
  int64_t published = 0;
  int64_t dropped_partial = 0;  // the first one, begun before the stream was seen from its start
  int64_t dropped_corrupt = 0;  // a sync/checksum error fell inside it
};

// Cuts the sample stream into revolutions at the start flag (or, right after lost bytes, where the angle
// wraps backwards: the flagged sample may be what was lost). A revolution in which an error fell is dropped, as is the
// first one (it began before the stream did). Beam times are made non-decreasing within a revolution.
class RevolutionAssembler {
 public:
  struct Params {
    double wrap_back_deg = 180.0;  // an angle this far below the previous one starts a new revolution
    std::size_t min_beams = 8;     // shorter revolutions are dropped as corrupt (a lost stretch)
  };
  RevolutionAssembler() : RevolutionAssembler(Params{}) {}
  explicit RevolutionAssembler(const Params& p) : p_(p) {}
  // Returns a finished revolution when this sample begins the next one. A sample with gap_before
  // makes the revolution under way corrupt (and the one it begins, unless it carries the start flag:
  // then that revolution's first samples are known to be there).
  std::optional<Revolution> push(const Sample& s);
  // The stream ended (port lost, scan restarted): the revolution under way is dropped; the next
  // sample starts over as if first.
  void restart();
  const RevolutionStats& stats() const { return stats_; }

 private:
  Params p_;
  Revolution cur_;
  bool started_ = false;   // a start has been seen: cur_ begins at a revolution's start
  bool corrupt_ = false;
  bool have_last_ = false;
  double last_angle_ = 0.0;
  RevolutionStats stats_;
};

}  // namespace botlab::rplidar
