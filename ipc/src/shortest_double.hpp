#pragma once
// The shortest round-trip text of a double, byte for byte what std::to_chars(first, last, value) writes (the
// fewest digits that read back to the same double; fixed or scientific, whichever is shorter, fixed on a
// tie), at about half its cost: the digits come from fmt's Dragonbox (the same shortest, nearest digits as
// libstdc++'s Ryu) and are laid out here. Values whose fixed form would need zeros appended after the digits
// (an integer ending in 0), zero, infinities and NaN go to std::to_chars. The CSV writes about 16 such
// numbers per 1 ms cycle.
namespace bikesim::ipc::detail {

// Writes at most 24 characters (and touches no byte after them); returns the end.
char* to_chars_shortest(char* out, double value) noexcept;

}  // namespace bikesim::ipc::detail
