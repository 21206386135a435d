//! Allocator tuning for tensor workloads.
//!
//! A forward or training pass allocates and frees many buffers of hundreds of kilobytes to a few
//! megabytes. glibc serves those from fresh `mmap`s and returns them on free (or trims them off
//! the heap), so every pass page-faults its memory in again (its cost is in
//! `docs/performance.md`). Raising the thresholds keeps freed memory for reuse.

/// Makes glibc keep freed memory for reuse instead of unmapping it (process-wide; a no-op on
/// other platforms). Call once at startup in programs that train or run networks.
pub fn tune_allocator() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        // From glibc's <malloc.h>.
        const M_TRIM_THRESHOLD: i32 = -1;
        const M_MMAP_THRESHOLD: i32 = -3;
        unsafe extern "C" {
            fn mallopt(param: i32, value: i32) -> i32;
        }
        // SAFETY: mallopt only changes allocator parameters; both values are within glibc's
        // accepted ranges (32 MiB is the largest mmap threshold it takes on 64-bit targets).
        unsafe {
            mallopt(M_MMAP_THRESHOLD, 32 << 20);
            mallopt(M_TRIM_THRESHOLD, 1 << 30);
        }
    }
}
