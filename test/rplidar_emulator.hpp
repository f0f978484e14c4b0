#pragma once
// A Slamtec RPLIDAR A1 emulator for tests: the device side of a pseudo-terminal, written from the public
// protocol description ("RPLIDAR Interface Protocol and Application Notes") and sharing nothing with the
// driver. It answers GET_HEALTH, GET_INFO, GET_SAMPLERATE, STOP, RESET, SCAN, FORCE_SCAN, EXPRESS_SCAN
// and MOTOR_PWM, and streams given revolutions on a schedule. The slave's path is published as a
// symlink at a fixed path that unplug() removes and plug() re-points at a new pty (a USB device that
// went away and came back under another name). Faults: a stray byte or a broken check bit / checksum
// in the middle of a revolution, a health status, the device closed.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace rplidar_emu {

using Clock = std::chrono::steady_clock;

struct EmuBeam {
  double angle_deg = 0;  // clockwise, [0, 360)
  double range_mm = 0;   // 0 = no return
};
struct EmuRevolution {
  std::vector<EmuBeam> beams;  // in the order the device measures them
  double start_s = -1;         // when it begins, from the emulator's origin (< 0: one period after the last)
  double period_s = 0.1;       // how long it takes; its beams are evenly spaced over it
};

enum class Fault { kStrayByte, kBadCheck };

struct EmulatorConfig {
  std::string link_path;         // symlink to the pty's slave (required)
  uint8_t model = 0x18;          // an A1
  uint8_t firmware_major = 1, firmware_minor = 29, hardware = 7;
  bool loop = true;              // repeat the revolutions forever; else stream each once, then go quiet
  Clock::time_point origin = Clock::now();  // the schedule's zero
};

struct SentRevolution {
  int index = 0;                 // into the revolutions given
  bool express = false;
  bool faulted = false;          // a fault was injected into it
  Clock::time_point last_byte;   // when the write of its last sample's bytes returned
  // When the bytes that let a host know it is complete were written: the next revolution's first
  // sample (SCAN), or the capsule after the one holding that sample (EXPRESS_SCAN: a capsule's angles
  // need the next capsule). Zero until then.
  Clock::time_point closed{};
};

class Emulator {
 public:
  Emulator(EmulatorConfig config, std::vector<EmuRevolution> revolutions);
  ~Emulator();
  Emulator(const Emulator&) = delete;
  Emulator& operator=(const Emulator&) = delete;

  bool start(std::string* error);  // opens the pty, makes the link, starts the device thread
  void unplug();                   // closes the pty and removes the link
  bool plug(std::string* error);   // a new pty, the link pointed at it
  // status 0 good, 1 warning, 2 error; an error also stops the stream (the device halts, as a real one).
  void set_health(uint8_t status, uint16_t code);
  // Moves the schedule's zero (a test that must first wait for the driver to connect).
  void set_origin(Clock::time_point origin);
  // The next revolution that starts gets this fault in its middle.
  void inject(Fault f);

  int commands(uint8_t cmd) const;          // requests of this command received so far
  std::vector<uint8_t> command_log() const;
  bool scanning() const { return scanning_; }
  std::vector<SentRevolution> sent() const;  // revolutions streamed completely
  std::string slave_path() const;

 private:
  struct StreamSample {
    double angle_deg = 0, range_mm = 0;
    bool start = false;
    int rev = 0;               // index into the revolutions
    bool last_of_rev = false;
    bool fault_here = false;   // the injected fault goes into this sample's bytes
    bool faulted_rev = false;
    Clock::time_point due;
  };
  void run();
  bool open_pty(std::string* error);
  void close_pty();
  void handle_bytes(const uint8_t* data, std::size_t n);
  void handle_request(uint8_t cmd, const std::vector<uint8_t>& payload);
  void reply(uint8_t type, uint32_t length, bool multiple, const std::vector<uint8_t>& payload);
  void write_bytes(const std::vector<uint8_t>& b);
  void begin_stream(bool express);
  Clock::time_point due_of(long cycle, int rev, int beam) const;
  Clock::time_point peek_due() const;  // of the sample under the cursor
  void advance();
  StreamSample take();
  void stream_due();
  void note_sent(const StreamSample& s);
  void close_open_revolutions();
  std::vector<uint8_t> encode_standard(const StreamSample& s);
  std::vector<uint8_t> encode_capsule(const std::vector<StreamSample>& group, double next_start_deg);

  EmulatorConfig cfg_;
  std::vector<EmuRevolution> revs_;
  std::vector<double> rev_start_s_;
  mutable std::mutex mu_;
  int master_ = -1, slave_ = -1;
  std::string slave_name_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> scanning_{false};
  bool express_ = false, first_capsule_ = false;
  uint8_t health_ = 0;
  uint16_t health_code_ = 0;
  int pending_faults_stray_ = 0, pending_faults_check_ = 0;
  std::vector<uint8_t> cmd_log_;
  std::vector<uint8_t> in_;          // request bytes not yet parsed
  // The stream cursor: cycle (loop count), revolution, beam.
  long cycle_ = 0;
  int rev_ = 0, beam_ = 0;
  bool exhausted_ = false;  // not looping, and every revolution streamed
  bool rev_faulted_ = false;
  int fault_beam_ = -1;
  Fault fault_kind_ = Fault::kStrayByte;
  std::vector<StreamSample> pending_;  // express: samples waiting for their capsule
  std::vector<SentRevolution> sent_;
  bool close_at_next_capsule_ = false;
  bool overrun_ = false;  // the last write found no room in time: drop until there is
};

}  // namespace rplidar_emu
