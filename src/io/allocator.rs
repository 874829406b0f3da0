//! Keeping freed memory in the process instead of handing it back to the
//! kernel after every use.
//!
//! A learning step allocates and frees tensors of several MiB each (a
//! batch of 64 windows of 11 frames, its convolution outputs and their
//! gradients). glibc's malloc serves blocks that large with `mmap` and
//! returns them with `munmap`, and trims the heap's top once 128 KiB are
//! free, so every step faults the same pages in again and the kernel
//! zeroes them: a sixth of a training run's time was spent in the kernel
//! (`perf`: page faults and `clear_page`). Raising the two thresholds keeps
//! those blocks in the heap for reuse. It changes where memory comes from,
//! never a computed value.

/// Raises glibc's `mmap` threshold to 256 MiB and its trim threshold to
/// 1 GiB for this process (a no-op elsewhere). Call it once, early, in a
/// command that trains.
pub fn keep_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt only sets malloc's tuning parameters; it is
    // documented as callable at any time and takes no pointers.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 256 << 20);
        libc::mallopt(libc::M_TRIM_THRESHOLD, 1 << 30);
    }
}
