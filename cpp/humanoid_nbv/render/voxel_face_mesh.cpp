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
  // Per face of a block slice: 0 none, 1 known occupied (black), 2 unknown, 3 + n landmark id n.
  std::uint32_t mask[kBlockSize][kBlockSize];
  for (int bx = 0; bx < dims.x(); bx += B)
    for (int by = 0; by < dims.y(); by += B)
      for (int bz = 0; bz < dims.z(); bz += B) {
        const int lo[3] = {bx, by, bz};
        const int hi[3] = {std::min(bx + B, dims.x()), std::min(by + B, dims.y()),
                           std::min(bz + B, dims.z())};
        Block block;
        for (int a = 0; a < 3; ++a) {
          block.lo[a] = static_cast<std::int16_t>(lo[a]);
          block.hi[a] = static_cast<std::int16_t>(hi[a]);
        }
        block.first[0] = static_cast<std::int32_t>(vertices.size());
        for (int d = 0; d < kDirections; ++d) {
          const int a = d / 2, pb = a == 0 ? 1 : (a == 1 ? 2 : 0),
                    pc = a == 0 ? 2 : (a == 1 ? 0 : 1);
          for (int slice = lo[a]; slice < hi[a]; ++slice) {
            const int nb = hi[pb] - lo[pb], nc = hi[pc] - lo[pc];
            bool any = false;
            for (int u = 0; u < nb; ++u)
              for (int w = 0; w < nc; ++w) {
                int v[3];
                v[a] = slice;
                v[pb] = lo[pb] + u;
                v[pc] = lo[pc] + w;
                std::uint32_t kind = 0;
                const std::int64_t index = snapshot.index(v[0], v[1], v[2]);
                const VoxelState st = states[index];
                if (st != VoxelState::Free &&
                    snapshot.state(v[0] + kNeighbour[d][0], v[1] + kNeighbour[d][1],
                                   v[2] + kNeighbour[d][2]) == VoxelState::Free) {
                  const std::uint32_t id = ids.idOfVoxel(index, st);
                  kind = ids.isLandmarkId(id) ? 3 + id : (st == VoxelState::Unknown ? 2 : 1);
                  ++voxelFaces;
                }
                mask[u][w] = kind;
                any = any || kind != 0;
              }
            if (!any) continue;
            // Greedy rectangles of equal kind (landmarks stay single faces).
            for (int u = 0; u < nb; ++u)
              for (int w = 0; w < nc; ++w) {
                const std::uint32_t kind = mask[u][w];
                if (kind == 0) continue;
                int width = 1, height = 1;
                if (kind < 3) {
                  while (u + width < nb && mask[u + width][w] == kind) ++width;
                  bool grow = true;
                  while (grow && w + height < nc) {
                    for (int x = 0; x < width; ++x)
                      if (mask[u + x][w + height] != kind) grow = false;
                    if (grow) ++height;
                  }
                }
                for (int x = 0; x < width; ++x)
                  for (int y = 0; y < height; ++y) mask[u + x][w + y] = 0;
                int v0[3];
                v0[a] = slice;
                v0[pb] = lo[pb] + u;
                v0[pc] = lo[pc] + w;
                const std::int64_t index0 = snapshot.index(v0[0], v0[1], v0[2]);
                const std::uint32_t base =
                    kind >= 3 ? kind - 3
                              : (kind == 2 ? ids.idOfVoxel(index0, VoxelState::Unknown) : 0u);
                for (const auto& c : kCorners[d]) {
                  int p[3];
                  p[a] = v0[a] + c[a];
                  p[pb] = v0[pb] + c[pb] * width;
                  p[pc] = v0[pc] + c[pc] * height;
                  const int info = d | c[0] << 3 | c[1] << 4 | c[2] << 5 | (kind == 2) << 6 |
                                   (width - 1) << 7 | (height - 1) << 11;
                  vertices.push_back(
                      {static_cast<std::int16_t>(p[0]), static_cast<std::int16_t>(p[1]),
                       static_cast<std::int16_t>(p[2]), static_cast<std::int16_t>(info), base});
                }
              }
          }
          block.first[d + 1] = static_cast<std::int32_t>(vertices.size());
        }
        if (block.first[kDirections] > block.first[0]) blocks.push_back(block);
      }
  requireArg(vertices.size() < 0x7FFFFFFFu, "face mesh too large: ", vertices.size() / 4, " quads");
  vertices.shrink_to_fit();
  blocks.shrink_to_fit();
}

std::size_t VoxelFaceMesh::byteSize() const {
  return sizeof(*this) + vertices.capacity() * sizeof(Vertex) + blocks.capacity() * sizeof(Block) +
         ids.byteSize() - sizeof(VoxelIds);
}

}  // namespace hnbv
