#pragma once
// `fracviz export-lammps SCENE.json [--variant NAME] -o DIR`: one run of a scene as the input of
// fracviz-lammps, DIR/in.lmp and DIR/data.lmp (results/LammpsInput.hpp, docs/lammps.md).
#include <CLI/CLI.hpp>

#include <filesystem>
#include <string>

namespace fracviz {

struct ExportLammpsOptions {
  std::filesystem::path scene;
  std::string variant;
  std::filesystem::path folder;
};

CLI::App* addExportLammpsCommand(CLI::App& app, ExportLammpsOptions& options);

// Throws SceneError or std::invalid_argument (LammpsExportRefused among them) for a scene, variant or
// folder it cannot export (exit 2), std::runtime_error where the files cannot be written (exit 1).
void runExportLammps(const ExportLammpsOptions& options);

}  // namespace fracviz
