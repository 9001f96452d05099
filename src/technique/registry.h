// The technique registry: one table, read by the GL path, the CPU path, the CLI and the tests.
#pragma once
#include <string>
#include <vector>

#include "technique/technique.h"

namespace shadelab {

const std::vector<Technique>& techniques();
// Throws Error naming the known techniques when there is no such name.
const Technique& findTechnique(const std::string& name);

}  // namespace shadelab
