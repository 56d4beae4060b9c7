#pragma once
// Numbers as text, fast, for the large tables (the cell tables of
// geometry::write_cell_tables: millions of numbers for a large packing).
//
// write_shortest(out, x) writes the shortest decimal text that reads back
// (strtod, std::from_chars, the csv readers) to exactly x, spelled as
// std::to_chars(first, last, x) spells it: the fixed form, or the exponent
// form ("2.5e-05", "1e+22") when that is shorter; large integers in fixed
// form exactly ("1152921504606846976"); "-0" for negative zero; "inf",
// "-inf". Every NaN is written "nan" (never "-nan"). It is the same text as
// std::to_chars with less than half its instructions (Dragonbox digits).
//
// write_integer(out, v) writes v in plain decimal.
//
// Both write at `out`, which must have room for number_text_room characters,
// and return the end of what they wrote.

#include <cstddef>
#include <cstdint>

namespace cellstress::io {

inline constexpr std::size_t number_text_room = 40;

char* write_shortest(char* out, double x);
char* write_integer(char* out, std::int64_t v);

}  // namespace cellstress::io
