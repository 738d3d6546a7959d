#pragma once
/// COLMAP dense workspaces (the output of image_undistorter + patch_match_stereo):
///   <workspace>/sparse/{cameras,images}.{bin,txt}      (or sparse/0/...)
///   <workspace>/stereo/depth_maps/<image name>.<type>.bin   type = geometric | photometric
/// Formats as documented by COLMAP ("Output format", and its src/mvs/mat.h for depth maps).

#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/camera.hpp"

namespace plan3d {

struct ColmapCamera {
  uint32_t id = 0;
  std::string model;  ///< e.g. "PINHOLE"
  uint64_t width = 0;
  uint64_t height = 0;
  std::vector<double> params;
  /// Pinhole intrinsics; throws InputError for models with non-zero distortion (undistort first).
  CameraIntrinsics intrinsics() const;
};

struct ColmapImage {
  uint32_t id = 0;
  uint32_t camera_id = 0;
  std::string name;
  Eigen::Quaterniond camera_from_world_rotation = Eigen::Quaterniond::Identity();  ///< qw qx qy qz
  Eigen::Vector3d camera_from_world_translation = Eigen::Vector3d::Zero();
  Eigen::Isometry3d worldFromCamera() const;
};

struct ColmapModel {
  std::map<uint32_t, ColmapCamera> cameras;
  std::vector<ColmapImage> images;
};

/// Reads cameras and images from a sparse model folder (binary preferred when both exist).
/// Throws InputError naming the file, the entry and the field for any malformed content.
ColmapModel readColmapModel(const std::string& sparse_dir);

/// Reads a COLMAP depth map ("W&H&C&" header, then float32 little-endian, row-major).
DepthImage readColmapDepthMap(const std::string& path);
void writeColmapDepthMap(const std::string& path, const DepthImage& depth);

struct ColmapWorkspace {
  std::vector<PosedDepth> images;
  std::vector<std::string> names;
  std::vector<std::string> skipped;  ///< registered images without a depth map
};

/// Reads a whole dense workspace into posed depth images. Nothing is returned unless every
/// file read is well formed; images without a depth map are listed in `skipped`.
ColmapWorkspace readColmapWorkspace(const std::string& workspace_dir,
                                    const std::string& depth_type = "geometric");

/// Writes a dense workspace (sparse model in text or binary, depth maps, empty points3D) so that
/// COLMAP and readColmapWorkspace can read it. PINHOLE cameras.
void writeColmapWorkspace(const std::string& workspace_dir, const std::vector<PosedDepth>& images,
                          bool binary, const std::string& depth_type = "geometric");

}  // namespace plan3d
