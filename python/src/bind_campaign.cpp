// Campaigns (include/cdcr/io/campaign.hpp) for a driver in Python whose workers run the points
// elsewhere (python/cdcr/campaign.py, on Dask): the submodule cdcr._cdcr._campaign. The rows,
// the table's rules (whole synced rows in index order, resume) and provenance are the
// library's, the same functions `cdcr campaign` uses; nothing of a row is made here.
#include <fmt/format.h>

#include <memory>
#include <tuple>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "cdcr/io/campaign.hpp"
#include "cdcr/io/provenance.hpp"
#include "cdcr/io/status.hpp"

namespace cdcr::python {
namespace {

using Files = std::vector<std::pair<std::string, std::string>>;

/// A loaded campaign file, shared by the tables and runs made from it.
struct CampaignHandle {
  std::shared_ptr<const io::CampaignSpec> spec;
};

py::tuple resultTuple(const io::CampaignPointResult& r) {
  py::list files;
  for (const auto& [name, content] : r.files) files.append(py::make_tuple(name, py::bytes(content)));
  return py::make_tuple(r.index, r.row, io::toString(r.status), files);
}

RunStatus statusFromText(const std::string& s) {
  for (const RunStatus st : {RunStatus::Ok, RunStatus::Diverged, RunStatus::Failed, RunStatus::Interrupted})
    if (io::toString(st) == s) return st;
  throw std::invalid_argument(fmt::format("campaign: '{}' is not a run status (ok, diverged, failed, interrupted)", s));
}

/// A table and the campaign it belongs to (kept alive with it).
struct TableHandle {
  std::shared_ptr<const io::CampaignSpec> spec;
  std::unique_ptr<io::CampaignTable> table;
  io::CampaignTable& open() const {
    if (!table) throw std::invalid_argument("campaign table: closed");
    return *table;
  }
};

}  // namespace

void bindCampaign(py::module_& parent) {
  py::module_ m = parent.def_submodule(
      "_campaign",
      "Campaigns for a driver whose workers run the points (cdcr.campaign): the rows and the table's rules are those of "
      "`cdcr campaign` (docs/campaigns.md).");

  // Module-local: cdcr._tuning binds the same classes again, with the tuning part installed.
  py::class_<CampaignHandle>(m, "Campaign", py::module_local(), "A loaded and checked campaign file (load).")
      .def_property_readonly(
          "size", [](const CampaignHandle& c) { return io::campaignSize(*c.spec); }, "The number of points.")
      .def_property_readonly(
          "source", [](const CampaignHandle& c) { return c.spec->source; }, "The campaign file.")
      .def_property_readonly(
          "base", [](const CampaignHandle& c) { return c.spec->base; }, "The base file.")
      .def_property_readonly(
          "command", [](const CampaignHandle& c) { return std::string(io::toString(c.spec->command)); },
          "What the base is and every point runs: simulate, compare, track or tune.")
      .def_property_readonly(
          "seed",
          [](const CampaignHandle& c) -> py::object {
            return c.spec->design == io::CampaignDesign::Grid ? py::none() : py::object(py::int_(c.spec->seed));
          },
          "The seed of a random or latin_hypercube design; None for a grid.");

  m.def(
      "command_of", [](const std::string& path) { return std::string(io::toString(io::campaignCommandOf(path))); }, py::arg("path"),
      "The command a campaign file names (io::campaignCommandOf): simulate, compare, track or tune; simulate for a file "
      "that does not read (load says why). A campaign of tune is loaded with cdcr._tuning._campaign.");

  m.def(
      "load",
      [](const std::string& path) {
        auto spec = std::make_shared<io::CampaignSpec>(io::loadCampaignFile(path));
        return CampaignHandle{std::move(spec)};
      },
      py::arg("path"),
      "Loads and checks a campaign file (io::loadCampaignFile); InvalidParameter with the message `cdcr campaign` prints.");

  m.def(
      "inputs",
      [](const std::string& path) {
        const io::ResolvedInputs in = io::resolvedCampaignInputs(path);
        py::list files;
        for (const auto& [name, content] : in.files) files.append(py::make_tuple(name, py::bytes(content)));
        return files;
      },
      py::arg("path"),
      "inputs/ of the campaign at `path` as a list of (name under inputs/, bytes): campaign.yaml (base: base/scenario.yaml, "
      "base/comparison.yaml or base/track.yaml) "
      "and the base resolved under base/. Written to a folder, its campaign.yaml gives the same points and rows.");

  m.def(
      "run_points",
      [](const CampaignHandle& c, int modules, bool closed_loop, const std::vector<long>& indices) {
        std::vector<io::CampaignPointResult> results;
        {
          py::gil_scoped_release release;
          results = io::runCampaignPoints(*c.spec, io::CampaignShape{modules, closed_loop}, indices);
        }
        py::list out;
        for (const io::CampaignPointResult& r : results) out.append(resultTuple(r));
        return out;
      },
      py::arg("campaign"), py::arg("modules"), py::arg("closed_loop"), py::arg("indices"),
      "Runs the points `indices` one after another (io::runCampaignPoints) for a table of shape (modules, closed_loop): a list "
      "of (index, row, status, [(file name, bytes), ...]), each row exactly as runs.csv gets it.");

  py::class_<TableHandle>(m, "Table", py::module_local(),
                          "The results table of a campaign folder (io::CampaignTable): checks every point and the folder, then takes "
                          "finished points in any order and writes their files and rows as `cdcr campaign` does.")
      .def(py::init([](const CampaignHandle& c, const std::string& out, bool resume, int threads) {
             return TableHandle{c.spec, std::make_unique<io::CampaignTable>(*c.spec, out, resume, threads)};
           }),
           py::arg("campaign"), py::arg("out"), py::arg("resume") = false, py::arg("threads") = 1)
      .def_property_readonly(
          "modules", [](const TableHandle& t) { return t.open().shape().modules; }, "Module columns of the table.")
      .def_property_readonly(
          "closed_loop", [](const TableHandle& t) { return t.open().shape().closed_loop; },
          "Whether the table has the control metrics' columns.")
      .def_property_readonly(
          "header", [](const TableHandle& t) { return t.open().header(); }, "The header line of runs.csv.")
      .def_property_readonly(
          "todo", [](const TableHandle& t) { return t.open().todo(); }, "The points without a row, ascending.")
      .def_property_readonly(
          "total", [](const TableHandle& t) { return t.open().total(); }, "The points of the campaign.")
      .def(
          "add",
          [](TableHandle& t, long index, std::string row, const std::string& status,
             std::vector<std::pair<std::string, std::string>> files) {
            io::CampaignPointResult r{index, std::move(row), std::move(files), statusFromText(status)};
            py::gil_scoped_release release;
            return t.open().add(std::move(r));
          },
          py::arg("index"), py::arg("row"), py::arg("status"), py::arg("files"),
          "Writes a finished point's files, then its row once every earlier point has one (rows that come early wait in "
          "memory); False, writing nothing, for a point already added (a task run twice).")
      .def(
          "add_all",
          [](TableHandle& t, const std::vector<std::tuple<long, std::string, std::string, Files>>& results) {
            std::vector<io::CampaignPointResult> rs;
            rs.reserve(results.size());
            for (const auto& [index, row, status, files] : results) rs.push_back({index, row, files, statusFromText(status)});
            py::gil_scoped_release release;
            return t.open().addAll(std::move(rs));
          },
          py::arg("results"),
          "add() of a list of (index, row, status, files) as run_points returns them, the rows they make next written in "
          "one write, synced once. Returns how many were taken (a point added before is not).")
      .def(
          "finish",
          [](TableHandle& t) {
            const io::CampaignResult r = t.open().finish();
            py::dict d;
            d["total"] = r.total;
            d["done_before"] = r.done_before;
            d["done"] = r.done;
            d["diverged"] = r.diverged;
            d["failed"] = r.failed;
            d["stopped"] = r.stopped;
            return d;
          },
          "The counts (total, done_before, done, diverged, failed, stopped); sorts a complete table whose rows were resumed "
          "out of order.")
      .def(
          "close", [](TableHandle& t) { t.table.reset(); }, "Closes runs.csv; the table takes no more rows.");

  m.def(
      "begin_record",
      [](const std::vector<std::string>& argv, const std::string& path, int threads) {
        std::vector<const char*> args;
        for (const std::string& a : argv) args.push_back(a.c_str());
        io::beginRun(static_cast<int>(args.size()), args.data(), "campaign");
        io::RunRecord& r = io::currentRun();
        r.inputs = io::resolvedCampaignInputs(path);
        r.threads = threads;
        const io::CampaignSpec spec = io::loadCampaignFile(path);
        if (spec.design != io::CampaignDesign::Grid) r.seeds = {{"seed", spec.seed}};
      },
      py::arg("argv"), py::arg("path"), py::arg("threads"),
      "Starts this process's run record for provenance.json: command campaign, `argv`, the campaign's inputs, `threads` "
      "(the workers' threads), its seed.");
  m.def("finish_folder", &io::finishCampaignFolder, py::arg("out"), py::arg("complete"),
        "Writes provenance.json and inputs/ into `out`; when `complete`, the marker .cdcr-run (cdcr rerun compares every file).");
}

}  // namespace cdcr::python
