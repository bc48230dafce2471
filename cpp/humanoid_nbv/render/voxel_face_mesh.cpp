#include "humanoid_nbv/render/voxel_face_mesh.h"

#include <algorithm>

#include "humanoid_nbv/core/check.h"

namespace hnbv {

namespace {

// Neighbour offset and the 4 corners (offsets from voxel (i, j, k)) of the face towards it,
// counter-clockwise seen from outside (right-hand rule gives the outward normal).
constexpr int kNeighbour[6][3] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                  {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
constexpr int kCorners[6][4][3] = {
    {{1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1}},  // +x
    {{0, 0, 0}, {0, 0, 1}, {0, 1, 1}, {0, 1, 0}},  // −x
    {{0, 1, 0}, {0, 1, 1}, {1, 1, 1}, {1, 1, 0}},  // +y
    {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}},  // −y
    {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}},  // +z
    {{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}},  // −z
};

}  // namespace

VoxelFaceMesh::VoxelFaceMesh(const GridSnapshot& snapshot, const std::vector<Landmark>& landmarks)
    : origin(snapshot.origin()), resolution(snapshot.resolution()), dims(snapshot.dims()) {
  requireArg(dims.maxCoeff() <= 32767,
             "snapshot too large for the face mesh (at most 32767 "
             "voxels per axis), got (",
             dims.x(), ", ", dims.y(), ", ", dims.z(), ")");
  requireArg(dims.minCoeff() > 0, "the snapshot is empty");
  ids = VoxelIds(snapshot, landmarks);
  const auto& states = snapshot.states();
  const int B = kBlockSize;
  for (int bx = 0; bx < dims.x(); bx += B)
    for (int by = 0; by < dims.y(); by += B)
      for (int bz = 0; bz < dims.z(); bz += B) {
        const int ex = std::min(bx + B, dims.x()), ey = std::min(by + B, dims.y()),
                  ez = std::min(bz + B, dims.z());
        Block block;
        block.lo = {static_cast<std::int16_t>(bx), static_cast<std::int16_t>(by),
                    static_cast<std::int16_t>(bz)};
        block.hi = {static_cast<std::int16_t>(ex), static_cast<std::int16_t>(ey),
                    static_cast<std::int16_t>(ez)};
        block.first[0] = static_cast<std::int32_t>(vertices.size());
        for (int d = 0; d < kDirections; ++d) {
          for (int i = bx; i < ex; ++i)
            for (int j = by; j < ey; ++j)
              for (int k = bz; k < ez; ++k) {
                const std::int64_t index = snapshot.index(i, j, k);
                if (states[index] == VoxelState::Free) continue;
                if (snapshot.state(i + kNeighbour[d][0], j + kNeighbour[d][1],
                                   k + kNeighbour[d][2]) != VoxelState::Free)
                  continue;
                const std::uint32_t id = ids.idOfVoxel(index);
                for (const auto& c : kCorners[d])
                  vertices.push_back({static_cast<std::int16_t>(i + c[0]),
                                      static_cast<std::int16_t>(j + c[1]),
                                      static_cast<std::int16_t>(k + c[2]), 0, id});
              }
          block.first[d + 1] = static_cast<std::int32_t>(vertices.size());
        }
        if (block.first[kDirections] > block.first[0]) blocks.push_back(block);
      }
  requireArg(vertices.size() < 0x7FFFFFFFu, "face mesh too large: ", vertices.size() / 4, " faces");
  vertices.shrink_to_fit();
  blocks.shrink_to_fit();
}

std::size_t VoxelFaceMesh::byteSize() const {
  return sizeof(*this) + vertices.capacity() * sizeof(Vertex) + blocks.capacity() * sizeof(Block) +
         ids.byteSize() - sizeof(VoxelIds);
}

}  // namespace hnbv
