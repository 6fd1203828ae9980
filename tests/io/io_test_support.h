// Helpers shared by the io tests: a temporary directory per test and small analytic data sets
// written by VTK's own writers (an independent implementation of the formats we read).
#pragma once
#include <gtest/gtest.h>
#include <unistd.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "funcvol/core/error.h"
#include "funcvol/data/samples.h"

namespace funcvol::test {

namespace fs = std::filesystem;

class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = "funcvol_io_" + std::to_string(::getpid()) + "_" +
                       std::to_string(counter++) + "_" + (info ? info->name() : "x");
    path_ = fs::temp_directory_path() / name;
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }
  fs::path operator/(const std::string& name) const { return path_ / name; }
  std::string str(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

// The analytic field the tests write and expect back, evaluated in float like the files hold it.
inline float field(double x, double y, double z, double t = 0) {
  return static_cast<float>(1.5 * x - 2.0 * y + 0.25 * z * z + 10 * t);
}

inline std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
}

inline void write_floats(const fs::path& file, const std::vector<float>& values) {
  std::ofstream out(file, std::ios::binary);
  out.write(reinterpret_cast<const char*>(values.data()),
            static_cast<std::streamsize>(values.size() * sizeof(float)));
}

// Scattered positions that are exact in float and not on a grid.
inline std::vector<Vec3> scattered_points(int n, float shift = 0) {
  std::vector<Vec3> points;
  for (int i = 0; i < n; ++i)
    points.push_back(
        Vec3{double(0.25f * float(i % 5) + shift), 0.5 * ((i * 7) % 3) - 1.0, 0.125 * i});
  return points;
}

inline vtkSmartPointer<vtkPoints> vtk_points(const std::vector<Vec3>& positions,
                                             bool double_precision = false) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  double_precision ? points->SetDataTypeToDouble() : points->SetDataTypeToFloat();
  for (const Vec3& p : positions) points->InsertNextPoint(p.x, p.y, p.z);
  return points;
}

// One named float array of the analytic field at the given positions.
inline vtkSmartPointer<vtkFloatArray> field_array(const std::vector<Vec3>& positions,
                                                  const std::string& name, double t = 0) {
  auto array = vtkSmartPointer<vtkFloatArray>::New();
  array->SetName(name.c_str());
  for (const Vec3& p : positions) array->InsertNextValue(field(p.x, p.y, p.z, t));
  return array;
}

// Checks positions and values against the analytic field, exactly.
inline void expect_field(const Samples& samples, const std::vector<Vec3>& positions, double t = 0) {
  ASSERT_TRUE(samples.points);
  ASSERT_EQ(samples.points->size(), positions.size());
  ASSERT_EQ(samples.values.size(), positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) {
    EXPECT_EQ(samples.points->positions[i], positions[i]) << "point " << i;
    const Vec3& p = positions[i];
    EXPECT_EQ(samples.values[i], field(p.x, p.y, p.z, t)) << "point " << i;
  }
}

// Runs f and returns the funcvol::Error message ("" and a test failure if nothing was thrown).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected funcvol::Error";
  return "";
}

}  // namespace funcvol::test
