// STL files: a cube round-trips through ASCII and binary; open, empty, truncated and garbage files are
// refused with the file's name; orientation is fixed by the signed volume.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "geometry/stl.hpp"

namespace {
using namespace scribesph;
using namespace scribesph::geometry;

// The unit cube [0,1]^3 scaled by `edge`, 12 outward triangles.
TriangleMesh cube(double edge = 1.0) {
  TriangleMesh m;
  for (int k = 0; k < 8; ++k)
    m.vertices.push_back(edge * Vec3{double(k & 1), double((k >> 1) & 1), double((k >> 2) & 1)});
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

std::string temp_path(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return (std::filesystem::temp_directory_path() /
          (std::string("scribesph_") + info->name() + "_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string error_of(const std::string& path) {
  try {
    load_stl_solid(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Stl, CubeIsClosedAndOutward) {
  const TriangleMesh m = cube();
  EXPECT_NO_THROW(check_closed(m, "cube"));
  EXPECT_NEAR(signed_volume(m), 1.0, 1e-15);
}

TEST(Stl, AsciiRoundTrip) {
  const std::string path = temp_path("cube.stl");
  write_stl_ascii(path, cube(2.5e-6));
  const TriangleMesh m = load_stl_solid(path);
  EXPECT_EQ(m.vertices.size(), 8u);  // welded
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_NEAR(signed_volume(m), std::pow(2.5e-6, 3), 1e-30);
  std::filesystem::remove(path);
}

TEST(Stl, BinaryRoundTripEvenWithSolidHeader) {
  const std::string path = temp_path("cube.stl");
  write_stl_binary(path, cube(3.0));
  std::string bytes = read_bytes(path);
  ASSERT_EQ(bytes.size(), 84u + 50u * 12u);
  std::memcpy(bytes.data(), "solid cube, but binary", 22);  // as some exporters write
  write_bytes(path, bytes);
  const TriangleMesh m = load_stl_solid(path);
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_NEAR(signed_volume(m), 27.0, 1e-9);
  std::filesystem::remove(path);
}

TEST(Stl, InwardMeshIsTurnedOutward) {
  TriangleMesh m = cube();
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  EXPECT_LT(signed_volume(m), 0.0);
  const std::string path = temp_path("inward.stl");
  write_stl_binary(path, m);
  EXPECT_NEAR(signed_volume(load_stl_solid(path)), 1.0, 1e-9);
  std::filesystem::remove(path);
}

TEST(Stl, RefusesBadFilesNamingThem) {
  const std::string missing = temp_path("missing.stl");
  EXPECT_NE(error_of(missing).find(missing), std::string::npos);

  const std::string empty = temp_path("empty.stl");
  write_bytes(empty, "");
  EXPECT_NE(error_of(empty).find("empty"), std::string::npos) << error_of(empty);
  write_bytes(empty, "solid nothing\nendsolid nothing\n");
  EXPECT_NE(error_of(empty).find("no triangles"), std::string::npos) << error_of(empty);

  TriangleMesh open = cube();
  open.triangles.pop_back();
  const std::string open_path = temp_path("open.stl");
  write_stl_ascii(open_path, open);
  EXPECT_NE(error_of(open_path).find("watertight"), std::string::npos) << error_of(open_path);
  EXPECT_NE(error_of(open_path).find(open_path), std::string::npos);

  TriangleMesh flipped = cube();
  std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
  const std::string flipped_path = temp_path("flipped.stl");
  write_stl_binary(flipped_path, flipped);
  EXPECT_NE(error_of(flipped_path).find("inconsistent orientation"), std::string::npos);

  const std::string truncated = temp_path("truncated.stl");
  write_stl_binary(truncated, cube());
  write_bytes(truncated, read_bytes(truncated).substr(0, 84 + 50 * 7 + 13));
  EXPECT_NE(error_of(truncated).find("truncated"), std::string::npos) << error_of(truncated);

  const std::string truncated_ascii = temp_path("truncated_ascii.stl");
  write_stl_ascii(truncated_ascii, cube());
  const std::string text = read_bytes(truncated_ascii);
  write_bytes(truncated_ascii, text.substr(0, text.size() / 2));
  EXPECT_NE(error_of(truncated_ascii).find("truncated"), std::string::npos) << error_of(truncated_ascii);

  const std::string garbage = temp_path("garbage.stl");
  write_bytes(garbage, "this is not a mesh at all\n");
  EXPECT_NE(error_of(garbage).find("not an STL"), std::string::npos) << error_of(garbage);
  write_bytes(garbage, "solid x\n facet normal 0 0 1\n outer loop\n vertex 0 0 zero\n");
  EXPECT_NE(error_of(garbage).find("not a number"), std::string::npos) << error_of(garbage);

  const std::string nan_path = temp_path("nan.stl");
  write_bytes(nan_path,
              "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 nan\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
              "endfacet\nendsolid x\n");
  EXPECT_NE(error_of(nan_path).find("NaN"), std::string::npos) << error_of(nan_path);

  for (const auto& p : {empty, open_path, flipped_path, truncated, truncated_ascii, garbage, nan_path})
    std::filesystem::remove(p);
}

}  // namespace
