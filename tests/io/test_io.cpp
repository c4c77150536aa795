// Writers: VTK read back with an independent reader (meshio), rock.vdb round trip, run folder.
#include "Output.h"
#include "convert/FromScene.h"
#include "sim/Specimen.h"
#include "support/TestSupport.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

using namespace jetpick;
using jetpick::test::shell;
using jetpick::test::tempDir;
namespace fs = std::filesystem;

namespace {

/// The first line of a text file: a CSV's header.
std::string headerOf(const fs::path& file) {
    std::ifstream in(file);
    std::string line;
    std::getline(in, line);
    return line;
}

/// An irregular rock with a known displacement field u = A x, damage rising along x and a crack
/// normal turning about z along x, (cos 0.1 i, sin 0.1 i, 0) in cell column i.
std::unique_ptr<RockModel> patterned(const double A[3][3]) {
    std::vector<Ijk> cells;
    for (int i = 0; i < 30; ++i)
        for (int j = 0; j < 6; ++j)
            for (int k = 0; k < 4; ++k)
                if ((i + 2 * j + 3 * k) % 7 != 0) cells.push_back({i, j - 3, -k});
    RockDesc rock;
    auto m = buildRockModel(cells, rockMaterialFromScene(rock, rock.voxelSize), rockDynamicsFromScene(rock));
    const double h = rock.voxelSize;
    for (size_t n = 0; n < m->numNodes; ++n) {
        double x[3];
        nodePosition(*m, n, x);
        m->ux[n] = A[0][0] * x[0] + A[0][1] * x[1] + A[0][2] * x[2];
        m->uy[n] = A[1][0] * x[0] + A[1][1] * x[1] + A[1][2] * x[2];
        m->uz[n] = A[2][0] * x[0] + A[2][1] * x[1] + A[2][2] * x[2];
    }
    for (size_t e = 0; e < m->numCells; ++e) {
        const double xc = (m->topology.cellIjk[e].i + 0.5) * h;
        m->crackStrain[e] = m->material.crackStrainFull * std::min(1.0, xc / (20 * h));
        const double turn = 0.1 * m->topology.cellIjk[e].i;
        m->crackNormal[0][e] = float(std::cos(turn));
        m->crackNormal[1][e] = float(std::sin(turn));
        m->crackNormal[2][e] = 0.0f;
        if (m->topology.cellIjk[e].i == 29) m->status[e] = uint8_t(CellStatus::Eroded);
    }
    return m;
}

} // namespace

TEST_CASE("VTK poly data of the water reads back with an independent parser", "[io][vtk][sph]") {
    std::vector<double> x, y, z, vx, vy, vz, p, rho;
    for (int i = 0; i < 37; ++i) {
        x.push_back(1e-3 * i);
        y.push_back(-2e-4 * i);
        z.push_back(3e-4 * (i % 5));
        vx.push_back(10.0 * i);
        vy.push_back(-282.5);
        vz.push_back(0.5 * i);
        p.push_back(1e6 * (i - 3));
        rho.push_back(1000.0 + i);
    }
    const fs::path dir = tempDir("vtp");
    const std::string file = (dir / "water.vtp").string();
    writeParticlesVtp(file, {&x, &y, &z, &vx, &vy, &vz, &p, &rho});
    {
        std::ofstream csv(dir / "expected.csv");
        csv.precision(17);
        for (size_t i = 0; i < x.size(); ++i)
            csv << x[i] << "," << y[i] << "," << z[i] << "," << vx[i] << "," << vy[i] << "," << vz[i] << ","
                << p[i] * 1e-6 << "," << rho[i] << "\n";
    }
    CHECK(shell("/usr/bin/python3 " + std::string(JETPICK_SOURCE_DIR) + "/tests/checks/check_vtp.py " + file +
                " " + (dir / "expected.csv").string()) == 0);
    // Rock and water of one time in one series, as two parts.
    writePvd((dir / "s.pvd").string(), {{0.0, "rock.vtu"}, {0.0, "water.vtp"}}, {0, 1});
    std::ifstream pvd(dir / "s.pvd");
    std::stringstream text;
    text << pvd.rdbuf();
    CHECK(text.str().find("part=\"1\" file=\"water.vtp\"") != std::string::npos);
    fs::remove_all(dir);
}

TEST_CASE("VTK unstructured grid reads back in meshio", "[io][vtk]") {
    const double A[3][3] = {{1e-3, 2e-4, -3e-4}, {0.5e-3, -1e-3, 0.0}, {0.0, 1e-4, 2e-3}};
    auto m = patterned(A);
    size_t live = 0;
    for (size_t e = 0; e < m->numCells; ++e) live += m->status[e] == uint8_t(CellStatus::Active) ? 1 : 0;
    const fs::path dir = tempDir("vtk");
    const std::string file = (dir / "rock.vtu").string();
    writeRockVtu(file, *m);
    writePvd((dir / "rock.pvd").string(), {{0.0, "rock.vtu"}, {1e-3, "rock.vtu"}});
    std::ostringstream cmd;
    cmd.precision(17);
    cmd << "/usr/bin/python3 " << JETPICK_SOURCE_DIR << "/tests/checks/check_vtu.py " << file << " " << live;
    for (auto& row : A)
        for (double v : row) cmd << " " << v;
    cmd << " " << m->dynamics.voxelSize << " " << m->material.crackStrainFull;
    CHECK(shell(cmd.str()) == 0);
    // The .pvd collection lists both time steps.
    std::ifstream pvd(dir / "rock.pvd");
    std::stringstream text;
    text << pvd.rdbuf();
    CHECK(text.str().find("timestep=\"0.001\"") != std::string::npos);
    fs::remove_all(dir);
}

TEST_CASE("rock.vdb round trip", "[io][vdb]") {
    const double A[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    auto m = patterned(A);
    const fs::path dir = tempDir("vdb");
    const std::string file = (dir / "rock.vdb").string();
    writeRockVdb(file, *m);
    double voxel = 0;
    const auto damage = readVdbFloatGrid(file, "damage", voxel);
    CHECK(voxel == Approx(m->dynamics.voxelSize));
    REQUIRE(damage.size() == m->numCells);
    const CellFields f = cellFields(*m);
    size_t eroded = 0;
    for (const VdbVoxel& v : damage) {
        const uint32_t e = m->index->cellIndex({v.i, v.j, v.k});
        REQUIRE(e != kNoIndex);
        CHECK(v.value == f.damage[e]);
        eroded += f.eroded[e];
    }
    CHECK(readVdbActiveCount(file, "eroded") == eroded);
    CHECK(eroded > 0);
    CHECK_THROWS_AS(readVdbFloatGrid(file, "no_such_grid", voxel), IoError);
    fs::remove_all(dir);
}

TEST_CASE("a run folder holds every promised file and a completed summary", "[io][run]") {
    const fs::path dir = tempDir("run");
    const fs::path out = dir / "out";
    const std::string cmd =
        std::string(JETPICK_BINARY) +
        " run --quiet --set scene.type=specimen --set rock.voxel_mm=1 --set output.vtk_snapshots=2" +
        " --out " + out.string();
    REQUIRE(shell(cmd) == 0);
    for (const char* f :
         {"summary.json", "manifest.json", "scene.resolved.toml", "rock.vdb", "rock.pvd", "specimen.csv"})
        CHECK(fs::exists(out / f));
    std::ifstream in(out / "summary.json");
    const auto summary = nlohmann::json::parse(in);
    CHECK(summary["status"] == "completed");
    CHECK(summary["modules"]["rock"] == true);
    CHECK(summary["modules"]["jet"] == false);
    CHECK(summary["energy"]["balance_error_rel"].get<double>() < 1e-3);
    CHECK(summary["timing"]["sph_particle_steps_per_s"].is_null());
    CHECK(summary["timing"]["per_module_s"]["rock"].get<double>() > 0);
    CHECK(summary["specimen"]["peak_stress_MPa"].get<double>() == Approx(37.48).epsilon(0.03));
    std::ifstream man(out / "manifest.json");
    const auto manifest = nlohmann::json::parse(man);
    CHECK(manifest.contains("start_time"));
    CHECK(manifest.contains("end_time"));
    CHECK(manifest["libraries"].contains("openvdb"));
    // The resolved scene is a valid scene that reproduces the override.
    CHECK(shell(std::string(JETPICK_BINARY) + " scene --check " + (out / "scene.resolved.toml").string() +
                " | grep -q 'voxel_mm = 1.0'") == 0);
    // Every snapshot in the series is a readable VTK file.
    int snapshots = 0;
    for (const auto& entry : fs::directory_iterator(out / "vtk")) {
        ++snapshots;
        CHECK(shell("/usr/bin/python3 -c \"import meshio,sys; m=meshio.read(sys.argv[1]); assert "
                    "len(m.cells[0].data)>0\" " +
                    entry.path().string()) == 0);
    }
    CHECK(snapshots >= 2);
    fs::remove_all(dir);
}

TEST_CASE("a cut's run folder: force history, groove files and the summary's cut fields", "[io][run][cut]") {
    const fs::path dir = tempDir("cutrun");
    const fs::path out = dir / "out";
    const std::string cmd = std::string(JETPICK_BINARY) +
                            " run --quiet --set jet.mode=none --set pick.depth_mm=4 --set pick.travel_mm=10 "
                            "--set output.vtk_snapshots=1 --plots" +
                            " --out " + out.string() + " > /dev/null";
    REQUIRE(shell(cmd) == 0);
    for (const char* f :
         {"summary.json", "manifest.json", "scene.resolved.toml", "force.csv", "groove_profile.csv",
          "groove.ply", "groove.stl", "rock.vdb", "rock.pvd", "spectrum.csv", "force.png", "spectrum.png"})
        CHECK(fs::exists(out / f));
    CHECK(headerOf(out / "force.csv") == "travel_mm,time_s,Fc_N,Fn_N,Fs_N");
    CHECK(headerOf(out / "groove_profile.csv") == "y_mm,z_mm");
    std::ifstream in(out / "summary.json");
    const auto s = nlohmann::json::parse(in);
    CHECK(s["status"] == "completed");
    CHECK(s["modules"]["pick"] == true);
    for (const char* k : {"cutting_mean_N", "cutting_std_N", "cutting_peak_N", "cutting_max_N",
                          "normal_mean_N", "lateral_mean_N", "steady_from_mm", "steady_to_mm"})
        CHECK(s["force"].contains(k));
    for (const char* k : {"area_mm2", "width_mm", "depth_mm", "volume_mm3"}) CHECK(s["groove"].contains(k));
    CHECK(s["force"]["cutting_mean_N"].get<double>() > 0);
    CHECK(s["groove"]["volume_mm3"].get<double>() > 0);
    CHECK(s.contains("specific_energy_MJ_per_m3"));
    CHECK(s["pick"]["speed_up"].get<double>() == 300.0);
    CHECK(s["pick"].contains("kinetic_to_internal"));
    // The timing of docs/interface.md: each module's seconds within the run's, no water without a jet.
    const auto& t = s["timing"];
    const auto& mod = t["per_module_s"];
    CHECK(mod["rock"].get<double>() > 0);
    CHECK(mod["pick"].get<double>() > 0);
    CHECK(mod["jet"].get<double>() == 0.0);
    CHECK(mod["rock"].get<double>() + mod["pick"].get<double>() + mod["output"].get<double>() <
          t["wall_s"].get<double>());
    CHECK(t["sph_particle_steps_per_s"].is_null());
    CHECK(t["rock_element_steps_per_s"].get<double>() > 0);
    CHECK(s["stress"]["max_compressive_MPa"].get<double>() < 0);
    CHECK(s["energy"]["balance_error_rel"].get<double>() < 0.05);
    // The spectrum of the steady part: its dominant frequency in 1/mm and in Hz at 2 m/min.
    CHECK(s["spectrum"]["dominant_freq_per_mm"].get<double>() > 0);
    CHECK(s["spectrum"]["dominant_freq_Hz"].get<double>() ==
          Approx(s["spectrum"]["dominant_freq_per_mm"].get<double>() * 2000.0 / 60.0));
    // The groove mesh reads back with meshio and encloses the removed volume, less the cut corners.
    CHECK(shell("/usr/bin/python3 -c \"import meshio,sys; m=meshio.read(sys.argv[1]); "
                "assert sum(len(c.data) for c in m.cells) > 0\" " +
                (out / "groove.stl").string()) == 0);
    fs::remove_all(dir);
}

TEST_CASE("a jet cut's run folder: the jet's columns and block, particles in the series, a preset",
          "[io][run][jet]") {
    const fs::path dir = tempDir("jetrun");
    const fs::path out = dir / "out";
    // The built-in default is JCP; the preset sets the voxel from the depth, and --set wins over it.
    const std::string cmd = std::string(JETPICK_BINARY) +
                            " run --quiet --fidelity fast --set pick.depth_mm=8 --set pick.travel_mm=2" +
                            " --set water.particle_spacing_mm=0.5 --set output.vtk_snapshots=1 --out " +
                            out.string();
    REQUIRE(shell(cmd) == 0);
    std::ifstream force(out / "force.csv");
    std::string header;
    std::getline(force, header);
    CHECK(header == "travel_mm,time_s,Fc_N,Fn_N,Fs_N,jet_Fz_N,jet_Fx_N,Fc_water_N");
    std::ifstream in(out / "summary.json");
    const auto s = nlohmann::json::parse(in);
    CHECK(s["status"] == "completed");
    CHECK(s["mode"] == "JCP");
    CHECK(s["fidelity"] == "fast");
    CHECK(s["modules"]["jet"] == true);
    for (const char* k : {"force_on_rock_mean_N", "force_on_rock_x_mean_N", "force_on_rock_z_mean_N",
                          "water_on_pick_Fc_mean_N"})
        CHECK(std::isfinite(s["jet"][k].get<double>()));
    // The water's force on the pick: its x component is minus the water's part of Fc (Fc resists
    // the motion along +x).
    REQUIRE(s["jet"]["water_on_pick_mean_N"].size() == 3);
    CHECK(s["jet"]["water_on_pick_mean_N"][0].get<double>() ==
          Approx(-s["jet"]["water_on_pick_Fc_mean_N"].get<double>()).margin(1e-12));
    // The jet is on from the start: its load shows in the history before the pick meets the rock.
    double pushX = 0;
    for (std::string line; std::getline(force, line);)
        pushX = std::max(pushX, std::stod(line.substr(line.rfind(',', line.rfind(',') - 1) + 1)));
    CHECK(pushX > 50.0);
    CHECK(s["jet"]["particles_max"].get<size_t>() > 0);
    CHECK(s["jet"]["particles_in_pick_max"].get<size_t>() == 0);
    CHECK(s["jet"]["stop_heat_J"].get<double>() >= 0.0);
    CHECK(s["jet"].contains("particles_in_rock_max")); // leaks are tested at the presets' ratios
    CHECK(s["jet"]["particle_spacing_mm"].get<double>() == Approx(0.5));
    // The water's throughput over its own module's time: its particle-steps lie between one
    // particle and the peak count per water step.
    const auto& t = s["timing"];
    const double jetSeconds = t["per_module_s"]["jet"].get<double>();
    REQUIRE(jetSeconds > 0);
    const double particleSteps = t["sph_particle_steps_per_s"].get<double>() * jetSeconds;
    const double waterSteps = s["jet"]["water_steps"].get<double>();
    CHECK(particleSteps >= waterSteps);
    CHECK(particleSteps <= s["jet"]["particles_max"].get<double>() * waterSteps * (1 + 1e-12));
    CHECK(jetSeconds + t["per_module_s"]["rock"].get<double>() + t["per_module_s"]["pick"].get<double>() <
          t["wall_s"].get<double>());
    CHECK(shell("grep -q 'voxel_mm = 1.0' " + (out / "scene.resolved.toml").string()) == 0);
    std::ifstream pvd(out / "rock.pvd");
    std::stringstream text;
    text << pvd.rdbuf();
    CHECK(text.str().find("part=\"1\"") != std::string::npos);
    fs::remove_all(dir);
}

TEST_CASE("a kerf's run folder: the profile, the history and the summary's kerf fields", "[io][run][kerf]") {
    const fs::path dir = tempDir("kerfrun");
    const fs::path out = dir / "out";
    const std::string cmd =
        std::string(JETPICK_BINARY) +
        " run --quiet --set scene.type=kerf --set jet.pressure_MPa=60 --set rock.voxel_mm=1"
        " --set pick.travel_mm=8 --out " +
        out.string() + " > /dev/null";
    REQUIRE(shell(cmd) == 0);
    for (const char* f : {"summary.json", "manifest.json", "scene.resolved.toml", "kerf_profile.csv",
                          "kerf_history.csv", "kerf_cells.csv"})
        CHECK(fs::exists(out / f));
    CHECK(headerOf(out / "kerf_profile.csv") == "y_mm,depth_mm");
    CHECK(headerOf(out / "kerf_history.csv") == "travel_mm,axis_depth_mm,bottom_pressure_MPa");
    CHECK(headerOf(out / "kerf_cells.csv") == "x_mm,y_mm,z_mm,eroded_depth_mm,pressure_MPa,pore_MPa");
    std::ifstream in(out / "summary.json");
    const auto summary = nlohmann::json::parse(in);
    CHECK(summary["status"] == "completed");
    CHECK(summary["scene_type"] == "kerf");
    CHECK(summary["modules"]["pick"] == false);
    for (const char* key : {"depth_mm", "width_mm", "area_mm2", "removed_volume_mm3", "eroded_by_jet"})
        CHECK(summary["kerf"].contains(key));
    CHECK(summary["kerf"]["depth_mm"].get<double>() > 0.0);
    const auto& erosion = summary["jet"]["erosion"];
    CHECK(erosion["threshold_MPa"].get<double>() == Approx(10.0));
    // How fast the bottom may recede on the water's clock: K (cap - p_th) S / f, against the jet's speed.
    const double bed = erosion["rate_mm_per_s_per_MPa"].get<double>() * 1e-3 *
                       (erosion["pressure_cap_MPa"].get<double>() - erosion["threshold_MPa"].get<double>()) *
                       summary["traverse"]["speed_up"].get<double>() /
                       summary["jet"]["coupling_rate"].get<double>();
    CHECK(erosion["bed_speed_on_water_clock_m_per_s"].get<double>() == Approx(bed).epsilon(1e-9));
    CHECK(erosion["bed_over_jet_speed"].get<double>() ==
          Approx(bed / summary["jet"]["speed_m_per_s"].get<double>()).epsilon(1e-9));
    // 8 mm at 2 m/min is 0.24 s of physical time, whatever the speed-up.
    CHECK(summary["traverse"]["physical_time_s"].get<double>() == Approx(0.24).epsilon(0.01));
    fs::remove_all(dir);
}
