#include "common/text_input.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <string>
#include <vector>

using namespace botlab;

namespace {
// A source that yields `text` in chunks of `step` bytes, then `repeat_byte` forever when >= 0.
ByteSource string_source(std::string text, size_t step, int repeat_byte = -1) {
  auto pos = std::make_shared<size_t>(0);
  return [text, step, repeat_byte, pos](char* buf, size_t cap) -> size_t {
    size_t n = std::min({cap, step, text.size() - *pos});
    if (n == 0 && repeat_byte >= 0) {
      n = std::min(cap, step);
      std::fill(buf, buf + n, static_cast<char>(repeat_byte));
      return n;
    }
    std::copy(text.begin() + static_cast<long>(*pos), text.begin() + static_cast<long>(*pos + n), buf);
    *pos += n;
    return n;
  };
}
std::vector<std::string> all_lines(LineReader& r) {
  std::vector<std::string> out;
  std::string l;
  while (r.next(&l)) out.push_back(l);
  return out;
}
}  // namespace

TEST(TextInput, SplitsLinesAcrossChunksAndStripsCarriageReturns) {
  for (size_t step : {1, 3, 7, 1000}) {
    LineReader r("t", string_source("a b\r\n\ncd\nlast", step));
    EXPECT_EQ(all_lines(r), (std::vector<std::string>{"a b", "", "cd", "last"})) << step;
    EXPECT_EQ(r.line_number(), 4);
  }
}

TEST(TextInput, ANulByteIsNotTextAndNamesLineAndOffset) {
  LineReader r("f.txt", string_source(std::string("ok\nbad") + '\0' + "x\n", 4));
  std::string l;
  try {
    all_lines(r);
    FAIL();
  } catch (const TextInputError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("f.txt:2: not a text file"), std::string::npos) << w;
    EXPECT_NE(w.find("offset 6"), std::string::npos) << w;
  }
}

TEST(TextInput, AnEndlessLineOrStreamStopsAtTheLimits) {
  TextLimits lim;
  lim.max_line_bytes = 1000;
  lim.max_total_bytes = 1 << 20;
  LineReader long_line("s", string_source("", 512, 'a'), lim);
  EXPECT_THROW(all_lines(long_line), TextInputError);
  LineReader endless("s", string_source("", 512, '\n'), lim);
  EXPECT_THROW(all_lines(endless), TextInputError);
  LineReader rest("s", string_source("", 512, ' '), lim);
  std::string text;
  EXPECT_THROW(rest.read_rest(&text), TextInputError);
  EXPECT_LE(text.size(), static_cast<size_t>(lim.max_total_bytes));
}

TEST(TextInput, DevZeroAndDirectoriesAreRefused) {
  EXPECT_THROW(read_text_file("/dev/zero"), TextInputError);
  EXPECT_THROW(read_text_file("/"), TextInputError);
  EXPECT_THROW(read_text_file("/no/such/file"), TextInputError);
}

TEST(TextInput, ReadRestReturnsEverythingAfterTheLinesRead) {
  LineReader r("t", string_source("head\nbody 1\nbody 2", 5));
  std::string l;
  ASSERT_TRUE(r.next(&l));
  EXPECT_EQ(l, "head");
  std::string rest;
  r.read_rest(&rest);
  EXPECT_EQ(rest, "body 1\nbody 2");
}

TEST(TextInput, AFifoWithoutAWriterIsAnEmptyInputNotAHang) {
  const std::string fifo = ::testing::TempDir() + "/text_input_test.fifo";
  ::unlink(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(read_text_file(fifo), "");
  ::unlink(fifo.c_str());
}

TEST(TextInput, AnExcerptIsShortAndPrintable) {
  EXPECT_EQ(quote_excerpt("abc"), "'abc'");
  EXPECT_EQ(quote_excerpt(std::string("a\x01\xff\\", 4)), "'a\\x01\\xff\\x5c'");
  EXPECT_EQ(quote_excerpt(std::string(100, 'x'), 5), "'xxxxx'...");
  EXPECT_EQ(quote_excerpt(""), "''");
}
