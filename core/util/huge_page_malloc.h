#pragma once
// glibc's malloc in transparent huge pages, for programs whose work is gigabytes of
// matrices or geometry (brt-compress, brt-render). Debian's kernel gives huge pages only
// to memory that asks (madvise); Eigen's matrices and Embree's trees come from malloc,
// which asks only when the tunable glibc.malloc.hugetlb=1 is set, and glibc reads tunables
// only when a program starts. So the program starts itself again, once, with the tunable
// set. Measured against glibc.malloc.hugetlb=0, two pairs each, 2 threads:
//   brt-compress transfer scenes/bunny_sponge.json: the compression 68.9 -> 52.0 s and
//   65.0 -> 49.6 s, the precompute unchanged, kernel time 26.9 -> 18.4 s;
//   brt-render scenes/bunny_sponge.json --mode ground-truth --spp 4 (5.8 GB of explicit
//   geometry): 23.6 -> 15.5 s and 23.9 -> 15.8 s.
// On the virtual machine this was measured on, touching a fresh gigabyte took 2.3 s in
// 4 KB pages and 0.1 to 0.8 s in 2 MB pages.
namespace brt {

// Replaces the process by `program` run with `argv` and GLIBC_TUNABLES extended by
// glibc.malloc.hugetlb=1, unless GLIBC_TUNABLES already names that tunable (the restarted
// program, or a caller who chose either way). Returns only when nothing was restarted:
// the tunable was already named, or the exec failed (the program then runs as it is, with
// GLIBC_TUNABLES as it was).
void restart_with_huge_page_malloc(const char* program, char** argv);

}  // namespace brt
