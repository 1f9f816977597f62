//! SIGINT and SIGTERM end the process without leaving temporaries. The two signals are
//! blocked in every thread (the mask is set before any thread starts, and threads inherit
//! it), and one thread takes them synchronously with `sigwait`: no handler ever interrupts the
//! Vulkan driver's threads (with a handler installed, an interrupted system call in lavapipe
//! crashed the process with SIGSEGV or SIGABRT in about one SIGTERM of four). That thread
//! removes the files still being written (`lightshow::output::remove_temporaries`) and ends the
//! process by the same signal, with its default action.

/// Blocks SIGINT and SIGTERM and starts the thread that waits for them. Call it first, before
/// any other thread exists. Where that fails, says so and goes on: the signals then end the
/// process as they would have without it.
pub fn remove_temporaries_on_exit() {
    // SAFETY: plain signal-mask calls on a set this function owns.
    let set = unsafe {
        let mut set: libc::sigset_t = std::mem::zeroed();
        libc::sigemptyset(&mut set);
        libc::sigaddset(&mut set, libc::SIGINT);
        libc::sigaddset(&mut set, libc::SIGTERM);
        let error = libc::pthread_sigmask(libc::SIG_BLOCK, &set, std::ptr::null_mut());
        if error != 0 {
            log::warn!(
                "cannot block SIGINT and SIGTERM ({}): an interrupted write may leave its temporary",
                std::io::Error::from_raw_os_error(error)
            );
            return;
        }
        set
    };
    let spawned = std::thread::Builder::new().name("signals".into()).spawn(move || {
        let mut signal = 0;
        // SAFETY: waits on the set blocked above.
        if unsafe { libc::sigwait(&set, &mut signal) } == 0 {
            let removed = lightshow::output::remove_temporaries();
            log::info!("signal {signal}: removed {removed} temporary file(s)");
            // Ended by the signal itself, as without this thread (a supervisor sees
            // WIFSIGNALED; a shell says 128 + n): its default action restored and the signal
            // unblocked here and raised. Nothing else runs: the other threads are inside the
            // Vulkan driver, and `exit`'s handlers and destructors would run under them.
            // Finished outputs were synced before their rename; nothing else is owed.
            // SAFETY: signal-state calls on this thread; the process ends in `raise`.
            unsafe {
                libc::signal(signal, libc::SIG_DFL);
                let mut only = std::mem::zeroed::<libc::sigset_t>();
                libc::sigemptyset(&mut only);
                libc::sigaddset(&mut only, signal);
                libc::pthread_sigmask(libc::SIG_UNBLOCK, &only, std::ptr::null_mut());
                libc::raise(signal);
                // Not reached; should the signal be ignored after all, exit as a shell would say.
                libc::_exit(128 + signal);
            }
        }
    });
    if let Err(e) = spawned {
        // Unblocked again, so that the signals still end the process.
        // SAFETY: as above.
        unsafe { libc::pthread_sigmask(libc::SIG_UNBLOCK, &set, std::ptr::null_mut()) };
        log::warn!("cannot start the signal thread ({e}): an interrupted write may leave its temporary");
    }
}
