// Groove meshing with OpenVDB (slow to compile: the only other io/ file with OpenVDB).
#include "GrooveMesh.h"

#include "Output.h"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <openvdb/openvdb.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <sstream>

namespace jetpick {

double TriangleMesh::enclosedVolume() const {
    double v = 0;
    for (const auto& t : triangles) {
        const auto& a = points[t[0]];
        const auto& b = points[t[1]];
        const auto& c = points[t[2]];
        v += double(a[0]) * (double(b[1]) * c[2] - double(b[2]) * c[1]) -
             double(a[1]) * (double(b[0]) * c[2] - double(b[2]) * c[0]) +
             double(a[2]) * (double(b[0]) * c[1] - double(b[1]) * c[0]);
    }
    return v / 6.0;
}

TriangleMesh grooveMesh(const std::vector<Ijk>& removed, double h) {
    openvdb::initialize();
    TriangleMesh mesh;
    if (removed.empty()) return mesh;
    auto grid = openvdb::FloatGrid::create(0.0f);
    auto xform = openvdb::math::Transform::createLinearTransform(h);
    xform->postTranslate(openvdb::Vec3d(0.5 * h, 0.5 * h, 0.5 * h)); // voxel centre = cell centre
    grid->setTransform(xform);
    {
        auto acc = grid->getAccessor();
        for (const Ijk& c : removed) acc.setValueOn(openvdb::Coord(c.i, c.j, c.k), 1.0f);
    }
    std::vector<openvdb::Vec3s> points;
    std::vector<openvdb::Vec3I> triangles;
    std::vector<openvdb::Vec4I> quads;
    openvdb::tools::volumeToMesh(*grid, points, triangles, quads, 0.5, 0.0);
    mesh.points.reserve(points.size());
    for (const auto& p : points) mesh.points.push_back({p.x(), p.y(), p.z()});
    for (const auto& t : triangles) mesh.triangles.push_back({t.x(), t.y(), t.z()});
    for (const auto& q : quads) {
        mesh.triangles.push_back({q.x(), q.y(), q.z()});
        mesh.triangles.push_back({q.x(), q.z(), q.w()});
    }
    // Orient the normals out of the removed region.
    if (mesh.enclosedVolume() < 0)
        for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
    return mesh;
}

void writePly(const std::string& path, const TriangleMesh& mesh) {
    std::ostringstream os;
    os << "ply\nformat ascii 1.0\ncomment jetpick groove surface, mm\n"
       << "element vertex " << mesh.points.size()
       << "\nproperty float x\nproperty float y\nproperty float z\n"
       << "element face " << mesh.triangles.size()
       << "\nproperty list uchar int vertex_indices\nend_header\n";
    char buf[96];
    for (const auto& p : mesh.points) {
        std::snprintf(buf, sizeof buf, "%.6g %.6g %.6g\n", p[0] * 1e3, p[1] * 1e3, p[2] * 1e3);
        os << buf;
    }
    for (const auto& t : mesh.triangles) os << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
    writeTextAtomic(path, os.str());
}

void writeStl(const std::string& path, const TriangleMesh& mesh) {
    std::string data(80, '\0');
    std::memcpy(data.data(), "jetpick groove surface, mm", 26);
    const uint32_t count = static_cast<uint32_t>(mesh.triangles.size());
    data.append(reinterpret_cast<const char*>(&count), 4);
    for (const auto& t : mesh.triangles) {
        float rec[12];
        const auto& a = mesh.points[t[0]];
        const auto& b = mesh.points[t[1]];
        const auto& c = mesh.points[t[2]];
        const float u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]},
                    v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        float n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
        const float len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        for (float& x : n) x = len > 0 ? x / len : 0.0f;
        std::memcpy(rec, n, sizeof n);
        for (int k = 0; k < 3; ++k) {
            const auto& p = mesh.points[t[k]];
            for (int i = 0; i < 3; ++i) rec[3 + 3 * k + i] = p[i] * 1e3f;
        }
        data.append(reinterpret_cast<const char*>(rec), sizeof rec);
        data.append(2, '\0');
    }
    writeTextAtomic(path, data);
}

} // namespace jetpick
