#include "Output.h"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace jetpick {
namespace fs = std::filesystem;

void writeTextAtomic(const std::string& path, const std::string& content) {
    const std::string tmp = path + ".partial";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) throw IoError("cannot write " + tmp);
        out << content;
        out.flush();
        if (!out) throw IoError("cannot write " + tmp);
    }
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) throw IoError("cannot rename " + tmp + " to " + path + ": " + ec.message());
}

void makeDirectory(const std::string& path) {
    std::error_code ec;
    fs::create_directories(path, ec);
    if (ec || !fs::is_directory(path)) throw IoError("cannot create directory " + path + ": " + ec.message());
}

namespace {

const char kB64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

void base64(const unsigned char* p, size_t n, std::string& out) {
    size_t i = 0;
    for (; i + 2 < n; i += 3) {
        const uint32_t v = (uint32_t(p[i]) << 16) | (uint32_t(p[i + 1]) << 8) | p[i + 2];
        out += kB64[(v >> 18) & 63];
        out += kB64[(v >> 12) & 63];
        out += kB64[(v >> 6) & 63];
        out += kB64[v & 63];
    }
    if (i < n) {
        uint32_t v = uint32_t(p[i]) << 16;
        if (i + 1 < n) v |= uint32_t(p[i + 1]) << 8;
        out += kB64[(v >> 18) & 63];
        out += kB64[(v >> 12) & 63];
        out += i + 1 < n ? kB64[(v >> 6) & 63] : '=';
        out += '=';
    }
}

/// One VTK inline binary block: the byte count (UInt32) and the data, each base64-encoded on its own
/// as VTK's writer does.
template <class T>
std::string vtkBlock(const std::vector<T>& values) {
    const auto bytes = static_cast<uint32_t>(values.size() * sizeof(T));
    std::string out;
    base64(reinterpret_cast<const unsigned char*>(&bytes), sizeof bytes, out);
    base64(reinterpret_cast<const unsigned char*>(values.data()), values.size() * sizeof(T), out);
    return out;
}

template <class T>
void dataArray(std::ostream& os, const char* type, const char* name, int components,
               const std::vector<T>& v) {
    os << "        <DataArray type=\"" << type << "\" Name=\"" << name << "\"";
    if (components > 1) os << " NumberOfComponents=\"" << components << "\"";
    os << " format=\"binary\">\n          " << vtkBlock(v) << "\n        </DataArray>\n";
}

} // namespace

void writeRockVtu(const std::string& path, const RockModel& m) {
    // Live cells and the nodes they use, renumbered densely.
    std::vector<int64_t> nodeMap(m.numNodes, -1);
    std::vector<float> points, displacement;
    std::vector<int64_t> connectivity, offsets;
    std::vector<uint8_t> types;
    const CellFields fields = cellFields(m);
    std::vector<float> damage, vonMises, pressure, plastic, crackStrain, crackNormal;
    // VTK_HEXAHEDRON corner order in terms of our local node a = ix + 2 iy + 4 iz.
    constexpr int vtkOrder[8] = {0, 1, 3, 2, 4, 5, 7, 6};
    for (size_t e = 0; e < m.numCells; ++e) {
        if (fields.eroded[e]) continue;
        for (int c = 0; c < 8; ++c) {
            const uint32_t n = m.topology.cellNodes[8 * e + vtkOrder[c]];
            if (nodeMap[n] < 0) {
                nodeMap[n] = static_cast<int64_t>(points.size() / 3);
                double x[3];
                nodePosition(m, n, x);
                for (double xi : x) points.push_back(static_cast<float>(xi));
                displacement.push_back(static_cast<float>(m.ux[n]));
                displacement.push_back(static_cast<float>(m.uy[n]));
                displacement.push_back(static_cast<float>(m.uz[n]));
            }
            connectivity.push_back(nodeMap[n]);
        }
        offsets.push_back(static_cast<int64_t>(connectivity.size()));
        types.push_back(12);
        damage.push_back(fields.damage[e]);
        vonMises.push_back(fields.vonMises[e] * 1e-6f);
        pressure.push_back(fields.pressure[e] * 1e-6f);
        plastic.push_back(fields.plasticStrain[e]);
        crackStrain.push_back(fields.crackStrain[e]);
        for (int i = 0; i < 3; ++i) crackNormal.push_back(fields.crackNormal[3 * e + i]);
    }
    std::ostringstream os;
    os << "<?xml version=\"1.0\"?>\n"
       << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
          "header_type=\"UInt32\">\n"
       << "  <UnstructuredGrid>\n"
       << "    <Piece NumberOfPoints=\"" << points.size() / 3 << "\" NumberOfCells=\"" << types.size()
       << "\">\n"
       << "      <Points>\n";
    dataArray(os, "Float32", "Points", 3, points);
    os << "      </Points>\n      <Cells>\n";
    dataArray(os, "Int64", "connectivity", 1, connectivity);
    dataArray(os, "Int64", "offsets", 1, offsets);
    dataArray(os, "UInt8", "types", 1, types);
    os << "      </Cells>\n      <PointData Vectors=\"displacement\">\n";
    dataArray(os, "Float32", "displacement", 3, displacement);
    os << "      </PointData>\n      <CellData Scalars=\"damage\">\n";
    dataArray(os, "Float32", "damage", 1, damage);
    dataArray(os, "Float32", "von_mises_MPa", 1, vonMises);
    dataArray(os, "Float32", "pressure_MPa", 1, pressure);
    dataArray(os, "Float32", "plastic_strain", 1, plastic);
    dataArray(os, "Float32", "crack_strain", 1, crackStrain);
    dataArray(os, "Float32", "crack_normal", 3, crackNormal);
    os << "      </CellData>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
    writeTextAtomic(path, os.str());
}

void writeParticlesVtp(const std::string& path, const ParticleFields& p) {
    const size_t n = p.x->size();
    std::vector<float> points(3 * n), velocity(3 * n), pressure(n), density(n);
    std::vector<int64_t> connectivity(n), offsets(n);
    for (size_t i = 0; i < n; ++i) {
        points[3 * i] = float((*p.x)[i]);
        points[3 * i + 1] = float((*p.y)[i]);
        points[3 * i + 2] = float((*p.z)[i]);
        velocity[3 * i] = float((*p.vx)[i]);
        velocity[3 * i + 1] = float((*p.vy)[i]);
        velocity[3 * i + 2] = float((*p.vz)[i]);
        pressure[i] = float((*p.pressure)[i] * 1e-6);
        density[i] = float((*p.density)[i]);
        connectivity[i] = int64_t(i);
        offsets[i] = int64_t(i + 1);
    }
    std::ostringstream os;
    os << "<?xml version=\"1.0\"?>\n"
       << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt32\">\n"
       << "  <PolyData>\n"
       << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"" << n
       << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
       << "      <Points>\n";
    dataArray(os, "Float32", "Points", 3, points);
    os << "      </Points>\n      <Verts>\n";
    dataArray(os, "Int64", "connectivity", 1, connectivity);
    dataArray(os, "Int64", "offsets", 1, offsets);
    os << "      </Verts>\n      <PointData Vectors=\"velocity\" Scalars=\"pressure_MPa\">\n";
    dataArray(os, "Float32", "velocity", 3, velocity);
    dataArray(os, "Float32", "pressure_MPa", 1, pressure);
    dataArray(os, "Float32", "density", 1, density);
    os << "      </PointData>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
    writeTextAtomic(path, os.str());
}

void writePvd(const std::string& path, const std::vector<std::pair<double, std::string>>& entries,
              const std::vector<int>& parts) {
    std::ostringstream os;
    os.precision(10);
    os << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
    for (size_t k = 0; k < entries.size(); ++k)
        os << "    <DataSet timestep=\"" << entries[k].first << "\" group=\"\" part=\""
           << (k < parts.size() ? parts[k] : 0) << "\" file=\"" << entries[k].second << "\"/>\n";
    os << "  </Collection>\n</VTKFile>\n";
    writeTextAtomic(path, os.str());
}

} // namespace jetpick
