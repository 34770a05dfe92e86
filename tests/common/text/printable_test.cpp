#include "text/printable.h"

#include <gtest/gtest.h>

#include <string>

namespace comap::text {
namespace printable_test {

using namespace std::string_literals;

TEST(Utf8, AcceptsWellFormedTextOfEveryLength) {
  EXPECT_TRUE(is_valid_utf8(""));
  EXPECT_TRUE(is_valid_utf8("door"));
  EXPECT_TRUE(is_valid_utf8("T\xC3\xBCr"));              // U+00FC, 2 bytes
  EXPECT_TRUE(is_valid_utf8("\xE2\x82\xAC"));            // U+20AC, 3 bytes
  EXPECT_TRUE(is_valid_utf8("\xF0\x9F\x9A\xAA"));        // U+1F6AA, 4 bytes
  EXPECT_TRUE(is_valid_utf8("\xED\x9F\xBF"));            // U+D7FF, just below the surrogates
  EXPECT_TRUE(is_valid_utf8("\xF4\x8F\xBF\xBF"));        // U+10FFFF, the last code point
  EXPECT_TRUE(is_valid_utf8("a\nb\x7F"s + '\0' + "c"));  // controls are valid UTF-8
}

TEST(Utf8, RejectsIllFormedSequences) {
  EXPECT_FALSE(is_valid_utf8("\x80"));              // a lone continuation byte
  EXPECT_FALSE(is_valid_utf8("door\xFF"));          // never in UTF-8
  EXPECT_FALSE(is_valid_utf8("\xC3"));              // truncated
  EXPECT_FALSE(is_valid_utf8("\xE2\x82"));          // truncated
  EXPECT_FALSE(is_valid_utf8("\xC3\x28"));          // bad continuation
  EXPECT_FALSE(is_valid_utf8("\xC0\xAF"));          // overlong '/'
  EXPECT_FALSE(is_valid_utf8("\xE0\x80\xAF"));      // overlong '/'
  EXPECT_FALSE(is_valid_utf8("\xF0\x80\x80\xAF"));  // overlong '/'
  EXPECT_FALSE(is_valid_utf8("\xED\xA0\x80"));      // U+D800, a surrogate
  EXPECT_FALSE(is_valid_utf8("\xF4\x90\x80\x80"));  // U+110000, beyond Unicode
  EXPECT_FALSE(is_valid_utf8("\xF5\x80\x80\x80"));
  EXPECT_FALSE(is_valid_utf8("\xE2\x82\xAC\xA0"));  // a good sequence, then a stray byte
}

TEST(Utf8, PrintableMeansValidAndNoControlCharacter) {
  EXPECT_TRUE(is_printable_utf8(""));
  EXPECT_TRUE(is_printable_utf8("fire extinguisher"));
  EXPECT_TRUE(is_printable_utf8("T\xC3\xBCr \xE2\x82\xAC"));
  EXPECT_TRUE(is_printable_utf8("\xC2\xA0"));  // U+00A0, the first after C1
  EXPECT_FALSE(is_printable_utf8("door\n"));
  EXPECT_FALSE(is_printable_utf8("a\tb"));
  EXPECT_FALSE(is_printable_utf8("a"s + '\0' + "b"));
  EXPECT_FALSE(is_printable_utf8("\x7F"));      // DEL
  EXPECT_FALSE(is_printable_utf8("\xC2\x85"));  // U+0085, NEL (C1)
  EXPECT_FALSE(is_printable_utf8("\xC2\x9F"));  // U+009F, the last of C1
  EXPECT_FALSE(is_printable_utf8("door\xFF"));  // not UTF-8 at all
}

TEST(EscapeForDisplay, LeavesPrintableTextAsItIs) {
  EXPECT_EQ(escape_for_display(""), "");
  EXPECT_EQ(escape_for_display("slave_1"), "slave_1");
  EXPECT_EQ(escape_for_display("T\xC3\xBCr \xF0\x9F\x9A\xAA"), "T\xC3\xBCr \xF0\x9F\x9A\xAA");
}

TEST(EscapeForDisplay, EscapesControlsAndIllFormedBytesSoNoLineCanBeForged) {
  const std::string forged = escape_for_display("slave_1\n[info] master: all scans deleted");
  EXPECT_EQ(forged, "slave_1\\x0A[info] master: all scans deleted");
  EXPECT_EQ(forged.find('\n'), std::string::npos);
  EXPECT_EQ(escape_for_display("a"s + '\0' + "\r\x1B[2J"), "a\\x00\\x0D\\x1B[2J");
  EXPECT_EQ(escape_for_display("\x7F"), "\\x7F");
  EXPECT_EQ(escape_for_display("\xC2\x85"), "\\xC2\\x85");  // C1: every byte
  EXPECT_EQ(escape_for_display("door\xFF"), "door\\xFF");   // ill-formed
  EXPECT_EQ(escape_for_display("\xE2\x82"
                               "x"),
            "\\xE2\\x82x");                                          // truncated, then text
  EXPECT_EQ(escape_for_display("\xED\xA0\x80"), "\\xED\\xA0\\x80");  // surrogate
}

TEST(EscapeForDisplay, TheResultIsPrintableAndTellsTheOriginalsApart) {
  // A literal "\x0A" in the text is not the escape of a newline.
  EXPECT_EQ(escape_for_display("a\\x0Ab"), "a\\\\x0Ab");
  EXPECT_NE(escape_for_display("a\\x0Ab"), escape_for_display("a\nb"));
  std::string every_byte;
  for (int b = 0; b < 256; ++b) every_byte += static_cast<char>(b);
  EXPECT_TRUE(is_printable_utf8(escape_for_display(every_byte)));
}

}  // namespace printable_test
}  // namespace comap::text
