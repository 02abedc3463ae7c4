//! CPU-time clocks and a median for the benchmark examples (`examples/mesh_rays.rs`,
//! `examples/trace_rays.rs`): on a shared machine wall time counts the other
//! processes' turns too; a thread's CPU time does not. NaN where `/proc` is missing.

#![allow(dead_code)]

/// The median (upper middle for an even count) of `v`.
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// This thread's CPU time in seconds (`/proc/thread-self/schedstat`, first field, ns).
pub fn thread_cpu() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(f64::NAN, |ns| ns * 1e-9)
}

/// The process's CPU time, all threads, in seconds (`/proc/self/stat` utime + stime, in
/// clock ticks of 1/100 s: coarse, fit for builds of a second or so).
pub fn process_cpu() -> f64 {
    let Ok(s) = std::fs::read_to_string("/proc/self/stat") else {
        return f64::NAN;
    };
    let Some(close) = s.rfind(')') else {
        return f64::NAN;
    };
    let f: Vec<&str> = s[close + 2..].split_whitespace().collect();
    let tick = |i: usize| f.get(i).and_then(|x| x.parse::<f64>().ok());
    match (tick(11), tick(12)) {
        (Some(u), Some(s)) => (u + s) / 100.0,
        _ => f64::NAN,
    }
}
