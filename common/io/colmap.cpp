#include "io/colmap.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "core/files.hpp"

namespace plan3d {
namespace fs = std::filesystem;
namespace {

struct ModelInfo {
  const char* name;
  int params;
};
// COLMAP's camera model ids and parameter counts (src/base/camera_models.h).
constexpr ModelInfo kModels[] = {
    {"SIMPLE_PINHOLE", 3}, {"PINHOLE", 4},  {"SIMPLE_RADIAL", 4},         {"RADIAL", 5},
    {"OPENCV", 8},         {"OPENCV_FISHEYE", 8}, {"FULL_OPENCV", 12},    {"FOV", 5},
    {"SIMPLE_RADIAL_FISHEYE", 4}, {"RADIAL_FISHEYE", 5}, {"THIN_PRISM_FISHEYE", 12}};
constexpr int kModelCount = sizeof(kModels) / sizeof(kModels[0]);

int modelIdOf(const std::string& name) {
  for (int i = 0; i < kModelCount; ++i)
    if (name == kModels[i].name) return i;
  return -1;
}

// Binary reading with bounds checks: every short read names the file and the entry.
class BinaryReader {
 public:
  BinaryReader(const std::string& path) : path_(path), data_(readFile(path, "colmap file")) {}
  template <typename T>
  T read(const std::string& what) {
    if (pos_ + sizeof(T) > data_.size()) throw InputError(path_, what, "file ends early (truncated)");
    T v;
    std::memcpy(&v, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::string readCString(const std::string& what) {
    const size_t end = data_.find('\0', pos_);
    if (end == std::string::npos) throw InputError(path_, what, "file ends inside a name (truncated)");
    std::string s = data_.substr(pos_, end - pos_);
    pos_ = end + 1;
    return s;
  }
  void skip(uint64_t bytes, const std::string& what) {
    if (bytes > data_.size() - pos_) throw InputError(path_, what, "file ends early (truncated)");
    pos_ += bytes;
  }
  bool atEnd() const { return pos_ == data_.size(); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string data_;
  size_t pos_ = 0;
};

std::vector<std::string> dataLines(const std::string& path) {
  std::istringstream in(readFile(path, "colmap file"));
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

bool isComment(const std::string& line) {
  const size_t p = line.find_first_not_of(" \t");
  return p == std::string::npos || line[p] == '#';
}

void checkCamera(const ColmapCamera& c, const std::string& where) {
  if (c.width == 0 || c.height == 0 || c.width > 100000 || c.height > 100000)
    throw InputError(where + " camera " + toText(c.id) + " size", toText(c.width) + "x" + toText(c.height),
                     "must be positive and at most 100000 pixels");
  for (size_t i = 0; i < c.params.size(); ++i) {
    if (!std::isfinite(c.params[i]))
      throw InputError(where + " camera " + toText(c.id) + " params[" + toText(i) + "]",
                       toText(c.params[i]), "must be finite");
  }
}

void checkImage(const ColmapImage& im, const ColmapModel& model, const std::string& where) {
  const auto& q = im.camera_from_world_rotation;
  if (!std::isfinite(q.w()) || !q.vec().allFinite() || !im.camera_from_world_translation.allFinite())
    throw InputError(where + " image " + toText(im.id) + " pose", im.name, "must be finite");
  if (std::abs(q.norm() - 1.0) > 1e-3)
    throw InputError(where + " image " + toText(im.id) + " quaternion", toText(q.norm()),
                     "must have unit norm");
  if (!model.cameras.count(im.camera_id))
    throw InputError(where + " image " + toText(im.id) + " camera_id", toText(im.camera_id),
                     "names no camera in cameras");
  if (im.name.empty() || im.name.find("..") != std::string::npos)
    throw InputError(where + " image " + toText(im.id) + " name", im.name, "must be a relative file name");
}

ColmapModel readText(const std::string& dir) {
  ColmapModel model;
  const std::string cams_path = dir + "/cameras.txt";
  for (const std::string& line : dataLines(cams_path)) {
    if (isComment(line)) continue;
    std::istringstream s(line);
    ColmapCamera c;
    if (!(s >> c.id >> c.model >> c.width >> c.height))
      throw InputError(cams_path, line, "expected: CAMERA_ID MODEL WIDTH HEIGHT PARAMS[]");
    const int id = modelIdOf(c.model);
    if (id < 0) throw InputError(cams_path + " camera " + toText(c.id) + " model", c.model, "unknown camera model");
    double v;
    while (s >> v) c.params.push_back(v);
    if (!s.eof()) throw InputError(cams_path + " camera " + toText(c.id), line, "parameters must be numbers");
    if (static_cast<int>(c.params.size()) != kModels[id].params)
      throw InputError(cams_path + " camera " + toText(c.id) + " params", toText(c.params.size()),
                       "model " + c.model + " needs " + toText(kModels[id].params));
    checkCamera(c, cams_path);
    model.cameras[c.id] = c;
  }
  const std::string imgs_path = dir + "/images.txt";
  const std::vector<std::string> lines = dataLines(imgs_path);
  // Two lines per image: the pose line, then the (possibly empty) 2D points line.
  for (size_t i = 0; i < lines.size(); ++i) {
    if (isComment(lines[i])) continue;
    std::istringstream s(lines[i]);
    ColmapImage im;
    double qw, qx, qy, qz, tx, ty, tz;
    if (!(s >> im.id >> qw >> qx >> qy >> qz >> tx >> ty >> tz >> im.camera_id))
      throw InputError(imgs_path + " line " + toText(i + 1), lines[i],
                       "expected: IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME");
    std::getline(s >> std::ws, im.name);
    im.camera_from_world_rotation = Eigen::Quaterniond(qw, qx, qy, qz);
    im.camera_from_world_translation = Eigen::Vector3d(tx, ty, tz);
    model.images.push_back(im);
    ++i;  // skip the points line
  }
  return model;
}

ColmapModel readBinary(const std::string& dir) {
  ColmapModel model;
  BinaryReader cams(dir + "/cameras.bin");
  const auto n_cams = cams.read<uint64_t>("num_cameras");
  for (uint64_t k = 0; k < n_cams; ++k) {
    const std::string what = "camera #" + toText(k);
    ColmapCamera c;
    c.id = cams.read<uint32_t>(what + " camera_id");
    const auto model_id = cams.read<int32_t>(what + " model_id");
    if (model_id < 0 || model_id >= kModelCount)
      throw InputError(cams.path() + " " + what + " model_id", toText(model_id), "unknown camera model");
    c.model = kModels[model_id].name;
    c.width = cams.read<uint64_t>(what + " width");
    c.height = cams.read<uint64_t>(what + " height");
    for (int p = 0; p < kModels[model_id].params; ++p) c.params.push_back(cams.read<double>(what + " params"));
    checkCamera(c, cams.path());
    model.cameras[c.id] = c;
  }
  if (!cams.atEnd()) throw InputError(cams.path(), "trailing bytes", "more data than num_cameras entries");
  BinaryReader imgs(dir + "/images.bin");
  const auto n_imgs = imgs.read<uint64_t>("num_reg_images");
  for (uint64_t k = 0; k < n_imgs; ++k) {
    const std::string what = "image #" + toText(k);
    ColmapImage im;
    im.id = imgs.read<uint32_t>(what + " image_id");
    double q[4], t[3];
    for (double& v : q) v = imgs.read<double>(what + " qvec");
    for (double& v : t) v = imgs.read<double>(what + " tvec");
    im.camera_from_world_rotation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    im.camera_from_world_translation = Eigen::Vector3d(t[0], t[1], t[2]);
    im.camera_id = imgs.read<uint32_t>(what + " camera_id");
    im.name = imgs.readCString(what + " name");
    const auto n_points = imgs.read<uint64_t>(what + " num_points2D");
    if (n_points > (1ull << 40)) throw InputError(imgs.path() + " " + what + " num_points2D", toText(n_points), "implausibly large");
    imgs.skip(n_points * 24, what + " points2D");  // x, y (double), point3D_id (int64)
    model.images.push_back(im);
  }
  if (!imgs.atEnd()) throw InputError(imgs.path(), "trailing bytes", "more data than num_reg_images entries");
  return model;
}

template <typename T>
void put(std::ostream& out, const T& v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof(T));
}

}  // namespace

CameraIntrinsics ColmapCamera::intrinsics() const {
  const int model_id = modelIdOf(model);
  CameraIntrinsics k;
  k.width_px = static_cast<int>(width);
  k.height_px = static_cast<int>(height);
  auto distortionFree = [&](size_t first) {
    for (size_t i = first; i < params.size(); ++i)
      if (params[i] != 0.0) return false;
    return true;
  };
  if (model_id == 0 || ((model_id == 2 || model_id == 3) && distortionFree(3))) {  // f, cx, cy [, k...]
    k.fx_px = k.fy_px = params[0];
    k.cx_px = params[1];
    k.cy_px = params[2];
  } else if (model_id == 1 || (model_id == 4 && distortionFree(4))) {  // fx, fy, cx, cy [, k1 k2 p1 p2]
    k.fx_px = params[0];
    k.fy_px = params[1];
    k.cx_px = params[2];
    k.cy_px = params[3];
  } else {
    throw InputError("camera " + toText(id) + " model", model,
                     "has lens distortion; run `colmap image_undistorter` and use its dense workspace");
  }
  k.check("camera " + toText(id));
  return k;
}

Eigen::Isometry3d ColmapImage::worldFromCamera() const {
  Eigen::Isometry3d camera_from_world = Eigen::Isometry3d::Identity();
  camera_from_world.linear() = camera_from_world_rotation.normalized().toRotationMatrix();
  camera_from_world.translation() = camera_from_world_translation;
  return camera_from_world.inverse();
}

ColmapModel readColmapModel(const std::string& sparse_dir) {
  std::error_code ec;
  if (!fs::is_directory(sparse_dir, ec)) throw InputError("colmap sparse model", sparse_dir, "no such folder");
  ColmapModel model;
  if (fs::exists(sparse_dir + "/cameras.bin") && fs::exists(sparse_dir + "/images.bin")) {
    model = readBinary(sparse_dir);
  } else if (fs::exists(sparse_dir + "/cameras.txt") && fs::exists(sparse_dir + "/images.txt")) {
    model = readText(sparse_dir);
  } else {
    throw InputError("colmap sparse model", sparse_dir,
                     "holds neither cameras.bin + images.bin nor cameras.txt + images.txt");
  }
  for (const ColmapImage& im : model.images) checkImage(im, model, sparse_dir);
  return model;
}

DepthImage readColmapDepthMap(const std::string& path) {
  const std::string data = readFile(path, "colmap depth map");
  // Header "W&H&C&": three '&'-terminated decimal numbers.
  size_t pos = 0;
  long dims[3];
  for (int i = 0; i < 3; ++i) {
    const size_t amp = data.find('&', pos);
    if (amp == std::string::npos || amp - pos > 9 || amp == pos)
      throw InputError(path, "header", "not a COLMAP array: expected \"width&height&channels&\"");
    const std::string num = data.substr(pos, amp - pos);
    if (num.find_first_not_of("0123456789") != std::string::npos)
      throw InputError(path, "header \"" + num + "\"", "expected a decimal number");
    dims[i] = std::stol(num);
    pos = amp + 1;
  }
  if (dims[0] <= 0 || dims[1] <= 0 || dims[0] > 100000 || dims[1] > 100000)
    throw InputError(path, toText(dims[0]) + "x" + toText(dims[1]), "depth map size must be positive");
  if (dims[2] != 1) throw InputError(path, "channels = " + toText(dims[2]), "a depth map has 1 channel");
  const size_t expected = static_cast<size_t>(dims[0]) * dims[1] * sizeof(float);
  if (data.size() - pos != expected)
    throw InputError(path, toText(data.size() - pos) + " data bytes",
                     "expected " + toText(expected) + " for " + toText(dims[0]) + "x" + toText(dims[1]));
  DepthImage depth(static_cast<int>(dims[0]), static_cast<int>(dims[1]));
  std::memcpy(depth.depth_m.data(), data.data() + pos, expected);
  for (float& d : depth.depth_m) {
    if (!std::isfinite(d) || d < 0) d = 0;  // COLMAP marks missing depth with 0
  }
  return depth;
}

void writeColmapDepthMap(const std::string& path, const DepthImage& depth) {
  writeFileAtomic(path, [&](std::ostream& out) {
    out << depth.width_px << "&" << depth.height_px << "&1&";
    out.write(reinterpret_cast<const char*>(depth.depth_m.data()),
              static_cast<std::streamsize>(depth.depth_m.size() * sizeof(float)));
  }, "colmap depth map");
}

ColmapWorkspace readColmapWorkspace(const std::string& dir, const std::string& depth_type) {
  if (depth_type != "geometric" && depth_type != "photometric")
    throw InputError("depth type", depth_type, "must be geometric or photometric");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError("colmap workspace", dir, "no such folder");
  std::string sparse = dir + "/sparse";
  if (!fs::exists(sparse + "/cameras.bin") && !fs::exists(sparse + "/cameras.txt") &&
      fs::is_directory(sparse + "/0", ec))
    sparse += "/0";
  const ColmapModel model = readColmapModel(sparse);
  if (model.images.empty()) throw InputError("colmap workspace", dir, "the sparse model has no images");
  ColmapWorkspace ws;
  for (const ColmapImage& im : model.images) {
    const std::string path = dir + "/stereo/depth_maps/" + im.name + "." + depth_type + ".bin";
    if (!fs::is_regular_file(path, ec)) {
      ws.skipped.push_back(im.name);
      continue;
    }
    PosedDepth pd;
    pd.depth = readColmapDepthMap(path);
    const ColmapCamera& cam = model.cameras.at(im.camera_id);
    pd.intrinsics = cam.intrinsics();
    // Depth maps may be smaller than the camera (image_undistorter --max_image_size).
    const double sx = static_cast<double>(pd.depth.width_px) / pd.intrinsics.width_px;
    const double sy = static_cast<double>(pd.depth.height_px) / pd.intrinsics.height_px;
    pd.intrinsics.fx_px *= sx;
    pd.intrinsics.cx_px *= sx;
    pd.intrinsics.fy_px *= sy;
    pd.intrinsics.cy_px *= sy;
    pd.intrinsics.width_px = pd.depth.width_px;
    pd.intrinsics.height_px = pd.depth.height_px;
    pd.world_from_camera = im.worldFromCamera();
    ws.images.push_back(std::move(pd));
    ws.names.push_back(im.name);
  }
  if (ws.images.empty())
    throw InputError("colmap workspace", dir,
                     "no image has a depth map in stereo/depth_maps/ (type " + depth_type + ")");
  return ws;
}

void writeColmapWorkspace(const std::string& dir, const std::vector<PosedDepth>& images, bool binary,
                          const std::string& depth_type) {
  const std::string sparse = dir + "/sparse";
  auto nameOf = [](size_t i) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "view_%04zu.png", i);
    return std::string(buf);
  };
  auto poseOf = [&](size_t i, Eigen::Quaterniond* q, Eigen::Vector3d* t) {
    const Eigen::Isometry3d camera_from_world = images[i].world_from_camera.inverse();
    *q = Eigen::Quaterniond(camera_from_world.linear());
    *t = camera_from_world.translation();
  };
  if (binary) {
    writeFileAtomic(sparse + "/cameras.bin", [&](std::ostream& out) {
      put<uint64_t>(out, images.size());
      for (size_t i = 0; i < images.size(); ++i) {
        const CameraIntrinsics& k = images[i].intrinsics;
        put<uint32_t>(out, static_cast<uint32_t>(i + 1));
        put<int32_t>(out, 1);  // PINHOLE
        put<uint64_t>(out, static_cast<uint64_t>(k.width_px));
        put<uint64_t>(out, static_cast<uint64_t>(k.height_px));
        for (double v : {k.fx_px, k.fy_px, k.cx_px, k.cy_px}) put<double>(out, v);
      }
    });
    writeFileAtomic(sparse + "/images.bin", [&](std::ostream& out) {
      put<uint64_t>(out, images.size());
      for (size_t i = 0; i < images.size(); ++i) {
        Eigen::Quaterniond q;
        Eigen::Vector3d t;
        poseOf(i, &q, &t);
        put<uint32_t>(out, static_cast<uint32_t>(i + 1));
        for (double v : {q.w(), q.x(), q.y(), q.z(), t.x(), t.y(), t.z()}) put<double>(out, v);
        put<uint32_t>(out, static_cast<uint32_t>(i + 1));
        const std::string name = nameOf(i);
        out.write(name.c_str(), static_cast<std::streamsize>(name.size() + 1));
        put<uint64_t>(out, 0);  // no 2D points
      }
    });
    writeFileAtomic(sparse + "/points3D.bin", [&](std::ostream& out) { put<uint64_t>(out, 0); });
  } else {
    writeFileAtomic(sparse + "/cameras.txt", [&](std::ostream& out) {
      out.precision(17);
      out << "# Camera list with one line of data per camera:\n"
             "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n";
      for (size_t i = 0; i < images.size(); ++i) {
        const CameraIntrinsics& k = images[i].intrinsics;
        out << i + 1 << " PINHOLE " << k.width_px << " " << k.height_px << " " << k.fx_px << " "
            << k.fy_px << " " << k.cx_px << " " << k.cy_px << "\n";
      }
    });
    writeFileAtomic(sparse + "/images.txt", [&](std::ostream& out) {
      out.precision(17);
      out << "# Image list with two lines of data per image:\n"
             "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
             "#   POINTS2D[] as (X, Y, POINT3D_ID)\n";
      for (size_t i = 0; i < images.size(); ++i) {
        Eigen::Quaterniond q;
        Eigen::Vector3d t;
        poseOf(i, &q, &t);
        out << i + 1 << " " << q.w() << " " << q.x() << " " << q.y() << " " << q.z() << " " << t.x()
            << " " << t.y() << " " << t.z() << " " << i + 1 << " " << nameOf(i) << "\n\n";
      }
    });
    writeFileAtomic(sparse + "/points3D.txt", [&](std::ostream& out) {
      out << "# 3D point list with one line of data per point:\n";
    });
  }
  for (size_t i = 0; i < images.size(); ++i) {
    writeColmapDepthMap(dir + "/stereo/depth_maps/" + nameOf(i) + "." + depth_type + ".bin",
                        images[i].depth);
  }
}

}  // namespace plan3d
