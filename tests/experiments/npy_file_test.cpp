// The .npy reader and writer: round trips and the headers it must refuse.
#include "experiments/io/npy_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "run_mapmaker.hpp"

namespace mm::exp {
namespace {

namespace fs = std::filesystem;

class NpyFile : public mm::test::ScratchDirTest {
 protected:
  NpyFile() : ScratchDirTest("npy") {}
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // A file with the given header dict (padded so the data start at a multiple
  // of 64) and n data bytes of zeros.
  std::string raw(const std::string& name, const std::string& dict, std::size_t n_bytes, char major = 1) {
    std::string h = dict;
    while ((10 + h.size() + 1) % 64 != 0) h += ' ';
    h += '\n';
    std::ofstream out(path(name), std::ios::binary);
    out.write("\x93NUMPY", 6);
    out.put(major);
    out.put(0);
    out.put(static_cast<char>(h.size() & 0xff));
    out.put(static_cast<char>(h.size() >> 8));
    if (major >= 2) out.write("\0\0", 2);
    out << h << std::string(n_bytes, '\0');
    return path(name);
  }

  std::string error_of(const std::string& p) {
    try {
      read_npy_header(p);
    } catch (const NpyError& e) {
      return e.what();
    }
    return "";
  }

};

TEST_F(NpyFile, DoublesRoundTripWithShapeAndValues) {
  std::vector<double> v(4 * 3);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = std::sin(static_cast<double>(i)) * 1e-5;
  v[5] = -0.0;
  v[7] = 1e300;
  write_npy(path("a.npy"), std::span<const double>(v), {4, 3});
  const auto h = read_npy_header(path("a.npy"));
  EXPECT_EQ(h.type, NpyType::f8);
  EXPECT_EQ(h.shape, (std::vector<std::size_t>{4, 3}));
  EXPECT_EQ(h.data_offset % 64, 0u);  // aligned as NumPy writes it
  EXPECT_EQ(h.shape_text(), "(4, 3)");
  const auto back = read_npy_f8(path("a.npy"), h, 0, 4);
  ASSERT_EQ(back.size(), v.size());
  for (std::size_t i = 0; i < v.size(); ++i) EXPECT_EQ(std::memcmp(&back[i], &v[i], 8), 0) << i;  // bit for bit
}

TEST_F(NpyFile, RowRangesReadOnlyThoseRows) {
  std::vector<double> v(10 * 2);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<double>(i);
  write_npy(path("r.npy"), std::span<const double>(v), {10, 2});
  const auto h = read_npy_header(path("r.npy"));
  const auto mid = read_npy_f8(path("r.npy"), h, 3, 6);
  EXPECT_EQ(mid, (std::vector<double>{6, 7, 8, 9, 10, 11}));
  EXPECT_TRUE(read_npy_f8(path("r.npy"), h, 4, 4).empty());
  EXPECT_THROW(read_npy_f8(path("r.npy"), h, 8, 11), NpyError);
}

TEST_F(NpyFile, IntegersOfBothWidthsReadAsInt64) {
  const std::vector<int64_t> big{-1, 0, int64_t{1} << 40, 7};
  const std::vector<int32_t> small{-5, 3, 2147483647};
  write_npy(path("i8.npy"), std::span<const int64_t>(big), {2, 2});
  write_npy(path("i4.npy"), std::span<const int32_t>(small), {3});
  const auto h8 = read_npy_header(path("i8.npy")), h4 = read_npy_header(path("i4.npy"));
  EXPECT_EQ(h8.type, NpyType::i8);
  EXPECT_EQ(h4.type, NpyType::i4);
  EXPECT_EQ(h4.shape_text(), "(3,)");
  EXPECT_EQ(read_npy_int(path("i8.npy"), h8, 0, 2), big);
  EXPECT_EQ(read_npy_int(path("i4.npy"), h4, 0, 3), (std::vector<int64_t>{-5, 3, 2147483647}));
  EXPECT_THROW(read_npy_f8(path("i8.npy"), h8, 0, 2), NpyError);  // not silently reinterpreted
}

TEST_F(NpyFile, EmptyArraysAndVersionTwoHeadersAreRead) {
  write_npy(path("e.npy"), std::span<const double>(), {0, 5});
  EXPECT_EQ(read_npy_header(path("e.npy")).shape, (std::vector<std::size_t>{0, 5}));
  const auto h = read_npy_header(raw("v2.npy", "{'shape': (2,), 'fortran_order': False, 'descr': '<f8', }", 16, 2));
  EXPECT_EQ(h.shape, (std::vector<std::size_t>{2}));  // keys in another order, 4-byte length
}

TEST_F(NpyFile, UnsupportedHeadersAreRefusedSayingWhy) {
  EXPECT_NE(error_of(raw("be.npy", "{'descr': '>f8', 'fortran_order': False, 'shape': (2,), }", 16)).find("big-endian"),
            std::string::npos);
  EXPECT_NE(error_of(raw("f4.npy", "{'descr': '<f4', 'fortran_order': False, 'shape': (2,), }", 8))
                .find("unsupported dtype '<f4'"),
            std::string::npos);
  EXPECT_NE(error_of(raw("fo.npy", "{'descr': '<f8', 'fortran_order': True, 'shape': (2, 2), }", 32))
                .find("fortran_order is True"),
            std::string::npos);
  const std::string truncated =
      error_of(raw("short.npy", "{'descr': '<f8', 'fortran_order': False, 'shape': (4,), }", 24));
  EXPECT_NE(truncated.find("holds 152 bytes, the <f8 array of shape (4,) needs 160"), std::string::npos) << truncated;
  EXPECT_NE(error_of(raw("nokey.npy", "{'descr': '<f8', 'shape': (1,), }", 8)).find("lacks"), std::string::npos);
  EXPECT_NE(error_of(raw("v9.npy", "{'descr': '<f8', 'fortran_order': False, 'shape': (1,), }", 8, 9))
                .find("version 9"),
            std::string::npos);
  std::ofstream(path("text.npy")) << "not numpy";
  EXPECT_NE(error_of(path("text.npy")).find("not a .npy file"), std::string::npos);
  EXPECT_NE(error_of(path("none.npy")).find("no such file"), std::string::npos);
}

// A 4 GiB header length was a bare std::bad_alloc (issue 31): refused with
// its number before any buffer is asked for.
TEST_F(NpyFile, AnImpossibleHeaderLengthIsRefusedByItsNumber) {
  std::ofstream f(path("huge.npy"), std::ios::binary);
  f.write("\x93NUMPY\x02\x00\xff\xff\xff\xff", 12);
  f << "{'descr': '<f8'}";
  f.close();
  const std::string e = error_of(path("huge.npy"));
  EXPECT_NE(e.find("header length 4294967295 bytes: more than any .npy header"), std::string::npos) << e;
}

TEST_F(NpyFile, WriterRefusesAShapeThatDoesNotMatchTheValues) {
  const std::vector<double> v(6);
  EXPECT_THROW(write_npy(path("w.npy"), std::span<const double>(v), {4, 2}), NpyError);
}

}  // namespace
}  // namespace mm::exp
