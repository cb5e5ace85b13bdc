// urplan: plan, verify, export and play back UR5 motions among capsule obstacles, in MuJoCo.
#include <CLI/CLI.hpp>
#include <csignal>
#include <exception>
#include <iostream>

#include "tools/cli.h"

int main(int argc, char** argv) {
  using namespace urplan::cli;
  // A video encoder that exits early must give an error, not kill urplan with SIGPIPE.
  std::signal(SIGPIPE, SIG_IGN);
  CLI::App app{
      "urplan: collision-free motion planning for a UR5 (or any 6-joint arm MJCF) in MuJoCo.\n"
      "Angles are radians unless --deg is given; results are JSON on stdout, messages on stderr.\n"
      "Exit status: 0 done/yes, 1 a negative answer, 2 bad input or usage, 3 internal error."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "urplan 0.1.0");
  Commands commands;
  RegisterFk(app, commands);
  RegisterCheck(app, commands);
  RegisterPlan(app, commands);
  RegisterVerify(app, commands);
  RegisterExport(app, commands);
  RegisterSend(app, commands);
  RegisterScene(app, commands);
#ifdef URPLAN_HAVE_RENDER
  RegisterPlay(app, commands);
#endif
  RegisterBench(app, commands);

  if (argc > 1 && argv[1][0] != '-') {
    std::vector<std::string> names;
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
      names.push_back(sub->get_name());
      known = known || sub->check_name(argv[1]);
    }
    if (!known) {
      std::cerr << "urplan: unknown command '" << argv[1]
                << "'; commands are: " << urplan::JoinNames(names) << ". Run 'urplan --help'.\n";
      return kExitBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "urplan: " << e.what() << "\nRun 'urplan --help' (or 'urplan COMMAND --help').\n";
    return kExitBadInput;
  }

  for (const Command& command : commands) {
    if (!command.app->parsed()) continue;
    std::string name = command.app->get_name();
    for (const CLI::App* p = command.app->get_parent(); p && p->get_parent(); p = p->get_parent()) {
      name = p->get_name() + " " + name;
    }
    try {
      return command.run();
    } catch (const urplan::InputError& e) {
      std::cerr << "urplan " << name << ": " << e.what() << "\n";
      return kExitBadInput;
    } catch (const std::exception& e) {
      std::cerr << "urplan " << name << ": internal error: " << e.what() << "\n";
      return kExitInternal;
    }
  }
  std::cerr << "urplan: no command given; run 'urplan --help'\n";
  return kExitBadInput;
}
