// MJCF files as urplan edits and writes them, shared by the scene editor (src/edit/scene_edit.h)
// and urplan scene new (src/edit/new_scene.h): reading the text with a cross-check, rewriting
// its relative paths for another folder, compiling text where it will be written, and numbers
// as urplan writes them.
#pragma once

#include <filesystem>
#include <initializer_list>
#include <string>

#include "src/edit/xml_text.h"
#include "src/model/mujoco_ptr.h"

namespace urplan {

// The shortest text that reads back as the same double.
std::string Number(double x);
// Numbers separated by spaces, as an MJCF attribute holds them.
std::string Numbers(std::initializer_list<double> values);

// Parses MJCF text with tinyxml2 (the library MuJoCo reads MJCF with) and scans it for offsets;
// checks that both see the same elements. Throws InputError naming `path`.
XmlText ReadMjcf(const std::string& text, const std::string& path);

// Rewrites the relative paths a file written at `from_dir` holds for a copy at `to_dir`.
void RewritePaths(XmlText& text, const std::filesystem::path& from_dir,
                  const std::filesystem::path& to_dir);

// The absolute folder of a file (the working folder for a bare name).
std::filesystem::path FolderOf(const std::string& path);

// Writes `text` to a new temporary MJCF file beside `out` (so that relative includes resolve as
// they will for `out`) and returns its name; the caller removes it.
std::string TemporaryBeside(const std::string& out, const std::string& tag,
                            const std::string& text);

// Compiles MJCF text as the file `out` would be (a temporary file beside it); throws
// InputError with MuJoCo's message.
void CompileAt(const std::string& text, const std::string& out);
// The model MJCF text compiles to as the file `out` would, or null with MuJoCo's message in
// *error (what CompileAt checks).
ModelPtr CompiledAt(const std::string& text, const std::string& out, std::string* error);

}  // namespace urplan
