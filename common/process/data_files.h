#pragma once
// The data a comap binary ships with (feature models, landmark knowledge, sim scenarios and
// worlds) lives in <prefix>/share/comap, beside the binary's <prefix>/bin: in the build tree
// that is build/share/comap (CMake copies the files there), once installed the install
// prefix's. Found from the running executable, never from the source tree.
#include <string>

namespace comap::process {

// The folder share/comap beside this executable's bin folder (may not exist).
std::string data_dir();
// data_dir()/relative (e.g. "master/models/landmarks.yaml"); the path is returned whether
// or not the file exists, so a caller's error can name where it looked.
std::string data_file(const std::string& relative);

}  // namespace comap::process
