// rock.vdb writer and reader. The only io/ file that includes OpenVDB (slow to compile).
#include "Output.h"

#include <filesystem>
#include <openvdb/openvdb.h>

namespace jetpick {

void writeRockVdb(const std::string& path, const RockModel& m) {
    openvdb::initialize();
    const double h = m.dynamics.voxelSize;
    // Cell (i, j, k) spans [i h, (i + 1) h]: its centre is the voxel centre of a transform with
    // origin at h / 2.
    auto xform = openvdb::math::Transform::createLinearTransform(h);
    xform->postTranslate(openvdb::Vec3d(0.5 * h, 0.5 * h, 0.5 * h));

    auto damage = openvdb::FloatGrid::create(0.0f);
    auto plastic = openvdb::FloatGrid::create(0.0f);
    auto vonMises = openvdb::FloatGrid::create(0.0f);
    auto eroded = openvdb::BoolGrid::create(false);
    const CellFields f = cellFields(m);
    {
        auto da = damage->getAccessor();
        auto pa = plastic->getAccessor();
        auto va = vonMises->getAccessor();
        auto ea = eroded->getAccessor();
        for (size_t e = 0; e < m.numCells; ++e) {
            const Ijk& c = m.topology.cellIjk[e];
            const openvdb::Coord ijk(c.i, c.j, c.k);
            da.setValueOn(ijk, f.damage[e]);
            pa.setValueOn(ijk, f.plasticStrain[e]);
            va.setValueOn(ijk, f.vonMises[e] * 1e-6f);
            if (f.eroded[e]) ea.setValueOn(ijk, true);
        }
    }
    openvdb::GridPtrVec grids;
    const std::pair<openvdb::GridBase::Ptr, const char*> named[] = {
        {damage, "damage"}, {plastic, "plastic_strain"}, {vonMises, "von_mises_MPa"}, {eroded, "eroded"}};
    for (const auto& [grid, name] : named) {
        grid->setName(name);
        grid->setTransform(xform->copy());
        grid->setGridClass(openvdb::GRID_UNKNOWN);
        grids.push_back(grid);
    }
    const std::string tmp = path + ".partial";
    try {
        openvdb::io::File file(tmp);
        file.write(grids);
        file.close();
    } catch (const openvdb::Exception& e) {
        throw IoError("cannot write " + tmp + ": " + e.what());
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw IoError("cannot rename " + tmp + " to " + path + ": " + ec.message());
}

namespace {
openvdb::GridBase::Ptr readGrid(const std::string& path, const std::string& name) {
    openvdb::initialize();
    try {
        openvdb::io::File file(path);
        file.open();
        auto grid = file.readGrid(name);
        file.close();
        return grid;
    } catch (const openvdb::Exception& e) {
        throw IoError("cannot read grid " + name + " from " + path + ": " + e.what());
    }
}
} // namespace

std::vector<VdbVoxel> readVdbFloatGrid(const std::string& path, const std::string& name, double& voxelSize) {
    auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(readGrid(path, name));
    if (!grid) throw IoError("grid " + name + " in " + path + " is not a float grid");
    voxelSize = grid->voxelSize()[0];
    std::vector<VdbVoxel> out;
    for (auto it = grid->cbeginValueOn(); it; ++it) {
        const openvdb::Coord c = it.getCoord();
        out.push_back({c.x(), c.y(), c.z(), *it});
    }
    return out;
}

size_t readVdbActiveCount(const std::string& path, const std::string& name) {
    return static_cast<size_t>(readGrid(path, name)->activeVoxelCount());
}

std::string vdbLibraryVersion() {
    return OPENVDB_LIBRARY_VERSION_STRING;
}

} // namespace jetpick
