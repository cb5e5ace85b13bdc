// urplan cache: the folder of compiled models (src/model/model_cache.h): where it is, and
// emptying it.
#include <iostream>

#include "cli/cli.h"
#include "src/model/model_cache.h"

namespace urplan::cli {
namespace {

std::string RequireFolder() {
  const std::string folder = ModelCacheFolder();
  if (folder.empty()) {
    throw InputError(
        "no model cache folder: none of URPLAN_CACHE_DIR, XDG_CACHE_HOME and HOME is set");
  }
  return folder;
}

}  // namespace

void RegisterCache(CLI::App& root, Commands& commands) {
  CLI::App* cache = root.add_subcommand(
      "cache",
      "The cache of compiled models (MJB) that spares a command MuJoCo's XML compiler: "
      "$URPLAN_CACHE_DIR, else $XDG_CACHE_HOME/urplan/models, else ~/.cache/urplan/models");
  cache->require_subcommand(1);
  CLI::App* path = cache->add_subcommand("path", "Print the cache's folder");
  commands.push_back({path, [] {
                        std::cout << RequireFolder() << "\n";
                        return kExitOk;
                      }});
  CLI::App* clear =
      cache->add_subcommand("clear", "Remove the cache's entries; print how many, and where");
  commands.push_back({clear, [] {
                        const std::string folder = RequireFolder();
                        const int removed = ClearModelCache(folder);
                        std::cout << "removed " << removed << (removed == 1 ? " entry" : " entries")
                                  << " from " << folder << "\n";
                        return kExitOk;
                      }});
  cache->footer(
      "The cache is used by every command that loads a scene; --no-cache (before or after the "
      "command)\nor URPLAN_NO_CACHE=1 turns it off for one run. Examples:\n"
      "  urplan cache path\n"
      "  urplan cache clear\n"
      "  urplan --no-cache plan --problem mjcf/problems/seed.json --out seed.json");
}

}  // namespace urplan::cli
