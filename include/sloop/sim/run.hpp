#pragma once
// sloop: forwarding header
// Running a loop belongs to the loop layer (docs/layers.md): this header moved
// to <sloop/loop/run.hpp> and forwards there for one release.
#include <sloop/loop/run.hpp>
