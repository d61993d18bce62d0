#include "app/ExportLammpsCommand.hpp"

#include "results/AtomicFile.hpp"
#include "results/LammpsInput.hpp"
#include "scene/SceneLoader.hpp"
#include "scene/SelectVariants.hpp"

#include <stdexcept>
#include <system_error>

namespace fracviz {

CLI::App* addExportLammpsCommand(CLI::App& app, ExportLammpsOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "export-lammps",
      "Write one run of a scene as the input of fracviz-lammps (LAMMPS with pair_style fractional):\n"
      "DIR/in.lmp and DIR/data.lmp. Then: cd DIR && mpirun -np 2 fracviz-lammps -in in.lmp");
  cmd->add_option("scene", o.scene, "the scene")->required()->type_name("SCENE.json");
  cmd->add_option("--variant", o.variant, "the variant to export (needed when the scene has more than one)")
      ->type_name("NAME");
  cmd->add_option("-o,--output", o.folder, "the folder to write: a new or empty one")->required()->type_name("DIR");
  cmd->footer("\nWrites DIR/in.lmp and DIR/data.lmp, nothing else. docs/lammps.md says what is exported.\n"
              "Exit codes: 0 success; 1 the files could not be written; 2 a bad scene, variant or folder, or a\n"
              "scene feature pair_style fractional cannot run yet (the scene key is named).");
  return cmd;
}

void runExportLammps(const ExportLammpsOptions& o) {
  if (o.folder.empty() || o.folder.native().front() == '-')
    throw std::invalid_argument("--output: expected a folder, got '" + o.folder.native() + "'");
  SceneSpec scene = loadScene(o.scene);
  if (scene.column) throw LammpsExportRefused("study: a column study is not a run LAMMPS can take; export a run scene");
  if (!o.variant.empty()) {
    scene = selectVariants(std::move(scene), {o.variant});
  } else if (scene.runs.size() > 1) {
    std::string names;
    for (const RunSpec& r : scene.runs) names += (names.empty() ? "" : ", ") + r.name;
    throw std::invalid_argument("--variant: the scene has " + std::to_string(scene.runs.size()) + " variants, name one (" +
                                names + ")");
  }
  const LammpsInput files = lammpsInputFor(scene.runs.front(), scene.name);

  // Only into a new or empty folder: nothing of the user's is replaced.
  std::error_code ec;
  const auto status = std::filesystem::symlink_status(o.folder, ec);
  if (status.type() == std::filesystem::file_type::not_found) {
    std::filesystem::create_directories(o.folder, ec);
    if (ec) throw std::runtime_error("cannot create " + o.folder.native() + ": " + ec.message());
  } else if (status.type() != std::filesystem::file_type::directory) {
    throw std::invalid_argument("--output: " + o.folder.native() + " exists and is not a folder");
  } else if (!std::filesystem::is_empty(o.folder, ec)) {
    throw std::invalid_argument("--output: " + o.folder.native() +
                                " is not empty; export-lammps writes only into a new or empty folder");
  }
  for (const auto& [name, text] : {std::pair{"data.lmp", &files.data}, std::pair{"in.lmp", &files.input}}) {
    AtomicFile file(o.folder / name);
    file.stream() << *text;
    file.commit();
  }
}

}  // namespace fracviz
