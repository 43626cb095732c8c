#pragma once
// sloop: forwarding header
// The header is named after what it defines, sampled_closed_loop: it moved to
// <sloop/loop/sampled_closed_loop.hpp> and forwards there for one release.
#include <sloop/loop/sampled_closed_loop.hpp>
