// runApp: the parsing, dispatch and exit codes shared by the cdcr executables (cdcr, and
// cdcr-tune behind `cdcr tune`).
#include <iostream>
#include <string>

#include "cli_util.hpp"
#include "commands.hpp"
#include "signals.hpp"
#include "cdcr/errors.hpp"
#include "cdcr/io/provenance.hpp"

namespace cdcr::cli {

int runApp(CLI::App& app, const std::vector<Command>& commands, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string what = e.what();
    if (const auto nl = what.find('\n'); nl != std::string::npos) what.resize(nl);
    std::cerr << "cdcr: " << what << " (see cdcr --help)\n";
    return kUsage;
  }
  try {
    for (const Command& c : commands)
      if (c.app->parsed()) {
        rejectEmptyValues(*c.app);
        io::beginRun(argc, argv, c.app->get_name());  // provenance.json of the folder it writes
        armStop(c.app->get_name());                   // tune, compare, track stop cleanly; the others end at a signal
        return c.run();
      }
  } catch (const UsageError& e) {
    std::cerr << "cdcr: " << e.what() << "\n";
    return kUsage;
  } catch (const cdcr::InvalidParameter& e) {
    std::cerr << "cdcr: " << e.what() << "\n";
    return kUsage;
  } catch (const std::logic_error& e) {
    std::cerr << "cdcr: internal error: " << e.what() << "\n";
    return kInternal;
  } catch (const std::exception& e) {
    std::cerr << "cdcr: error: " << e.what() << "\n";
    return kFailure;
  }
  return kUsage;
}

}  // namespace cdcr::cli
