// urplan: plan, verify, export and play back UR5 motions among capsule obstacles, in MuJoCo.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <csignal>
#include <exception>
#include <filesystem>
#include <functional>
#include <iostream>
#include <string_view>

#include "cli/cli.h"
#include "src/core/names.h"
#include "src/model/model_cache.h"
#include "src/model/mujoco_handlers.h"
#include "src/platform/interrupt.h"

int main(int argc, char** argv) {
  using namespace urplan::cli;
  // A video encoder that exits early must give an error, not kill urplan with SIGPIPE.
  std::signal(SIGPIPE, SIG_IGN);
  // SIGINT/SIGTERM/SIGHUP remove the temporaries of atomic writes: no partial output files.
  urplan::InstallInterruptHandlers();
  CLI::App app{
      "urplan: collision-free motion planning for a UR5 (or any 6-joint arm MJCF) in MuJoCo.\n"
      "Angles are radians unless --deg is given; results are JSON on stdout, messages on stderr.\n"
      "Exit status: 0 done/yes, 1 a negative answer, 2 bad input or usage, 3 internal error."};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("urplan ") + URPLAN_VERSION);
  // A flag of the top level that a command's options may carry too (urplan plan ... --no-cache):
  // options a command does not know fall through to the top level (set before the commands are
  // added, which inherit it).
  bool no_cache = false;
  app.add_flag("--no-cache", no_cache,
               "Compile every model with MuJoCo's XML compiler, without the cache of compiled "
               "models (urplan cache path; URPLAN_NO_CACHE=1 does the same)");
  app.fallthrough();
  Commands commands;
  RegisterFk(app, commands);
  RegisterCheck(app, commands);
  RegisterIk(app, commands);
  RegisterPlan(app, commands);
  RegisterVerify(app, commands);
  RegisterExport(app, commands);
  RegisterSend(app, commands);
  RegisterStatus(app, commands);
  RegisterScene(app, commands);
  RegisterTask(app, commands);
  RegisterCache(app, commands);
  RegisterModel(app, commands);
#ifdef URPLAN_HAVE_RENDER
  RegisterPlay(app, commands);
#endif
  RegisterBench(app, commands);

  // Every number option must be finite: CLI11's Range and PositiveNumber let NaN through (every
  // comparison with NaN is false).
  {
    const CLI::Validator finite(
        [](std::string& text) {
          double x = 0.0;
          try {
            x = std::stod(text);
          } catch (const std::exception&) {
            return std::string();  // not a number: the option's own conversion says so
          }
          return std::isfinite(x) ? std::string() : "'" + text + "' is not a finite number";
        },
        "");
    std::function<void(CLI::App*)> add = [&](CLI::App* level) {
      for (CLI::Option* option : level->get_options([](const CLI::Option*) { return true; })) {
        if (option->get_type_name().find("FLOAT") != std::string::npos) option->check(finite);
      }
      for (CLI::App* sub : level->get_subcommands([](const CLI::App*) { return true; })) add(sub);
    };
    add(&app);
  }

  // A word where a command is expected must name one, at every level ("urplan scene paint");
  // a flag the command does not have is refused before its required options are asked for
  // ("urplan plan --hlep"), each with the nearest name when one is close.
  const CLI::App* level = &app;
  std::string path = "urplan";
  {
    for (int i = 1; i < argc && (argv[i][0] != '-' || std::string_view(argv[i]) == "--no-cache");
         ++i) {
      if (argv[i][0] == '-') continue;  // --no-cache before the command
      const auto subs = level->get_subcommands([](const CLI::App*) { return true; });
      if (subs.empty()) break;
      const CLI::App* next = nullptr;
      std::vector<std::string> names;
      for (const CLI::App* sub : subs) {
        names.push_back(sub->get_name());
        if (sub->check_name(argv[i])) next = sub;
      }
      if (!next) {
        const auto positionals =
            level->get_options([](const CLI::Option* o) { return o->get_positional(); });
        if (!positionals.empty()) break;  // the word is an argument
        std::cerr << path << ": unknown command '" << argv[i] << "'"
                  << urplan::DidYouMean(argv[i], names)
                  << "; commands are: " << urplan::JoinNames(names) << ". Run '" << path
                  << " --help'.\n";
        return kExitBadInput;
      }
      level = next;
      path += " " + next->get_name();
    }
  }
  {
    std::vector<std::string> flags;
    for (const CLI::App* a = level; a; a = a->get_parent()) {
      for (const CLI::Option* o : a->get_options([](const CLI::Option*) { return true; })) {
        for (const std::string& name : o->get_lnames()) flags.push_back("--" + name);
      }
    }
    flags.push_back("--help");
    for (int i = 1; i < argc; ++i) {
      const std::string_view arg(argv[i]);
      if (arg == "--") break;  // what follows is not an option
      if (arg.size() < 3 || arg.substr(0, 2) != "--") continue;
      const std::string flag(arg.substr(0, arg.find('=')));
      if (std::find(flags.begin(), flags.end(), flag) != flags.end()) continue;
      std::cerr << path << ": unknown option '" << flag << "'" << urplan::DidYouMean(flag, flags)
                << ". Run '" << path << " --help'.\n";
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

  if (no_cache) urplan::SetModelCacheEnabled(false);
  for (const Command& command : commands) {
    if (!command.app->parsed()) continue;
    std::string name = command.app->get_name();
    for (const CLI::App* p = command.app->get_parent(); p && p->get_parent(); p = p->get_parent()) {
      name = p->get_name() + " " + name;
    }
    try {
      return command.run();
    } catch (const urplan::Interrupted& e) {
      std::cerr << "urplan " << name << ": " << e.what() << "; no output was left\n";
      std::signal(e.signal(), SIG_DFL);
      std::raise(e.signal());
      return 128 + e.signal();
    } catch (const urplan::InputError& e) {
      std::cerr << "urplan " << name << ": " << e.what() << "\n";
      return kExitBadInput;
    } catch (const std::filesystem::filesystem_error& e) {
      // A path the user gave that the system refuses.
      std::cerr << "urplan " << name << ": " << e.code().message() << ": '" << e.path1().string()
                << "'\n";
      return kExitBadInput;
    } catch (const urplan::MujocoError& e) {
      // MuJoCo raised an error (src/model/mujoco_handlers.h); unwinding removed partial outputs.
      std::cerr << "urplan: internal error in MuJoCo: " << e.what() << "\n";
      return kExitInternal;
    } catch (const std::exception& e) {
      std::cerr << "urplan " << name << ": internal error: " << e.what() << "\n";
      return kExitInternal;
    }
  }
  std::cerr << "urplan: no command given; run 'urplan --help'\n";
  return kExitBadInput;
}
