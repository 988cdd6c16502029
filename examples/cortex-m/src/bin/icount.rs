//! Instruction counts: each measured call sits between the marker functions
//! `icount_start` and `icount_stop`; `.ci/cortex-m.sh` runs this binary
//! under QEMU with one instruction per translation block and counts the
//! executed instructions between the markers in the execution trace. The
//! names are printed over semihosting in the same order, before each
//! measurement; the first, `calibration`, measures the markers and input
//! passing alone and is subtracted from the others.
#![no_std]
#![no_main]

use core::hint::black_box;

use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hprintln};
use formfactor::{
    Unoccluded, Vec3, point_to_disk, point_to_disk_exact, point_to_point, point_to_polygon,
    point_to_polygon_disks,
};
use formfactor_cortex_m::volatile::input;
use formfactor_cortex_m::{icount_start, icount_stop};

static O: Vec3 = Vec3::ZERO;
static Z: Vec3 = Vec3::Z;
static ABOVE: Vec3 = Vec3::new(0.0, 0.0, 1.0);
static DOWN: Vec3 = Vec3::new(0.0, 0.0, -1.0);
static DISK_AREA: f32 = core::f32::consts::PI;
/// A tilted disk wholly in front of the receiver (the exact disk's plain
/// path): centre, normal, radius.
static FRONT: (Vec3, Vec3, f32) = (Vec3::new(0.3, 0.2, 1.0), Vec3::new(-0.2, 0.1, -1.0), 0.5);
/// A disk straddling the tangent plane, half visible, its radius half the
/// distance (Lambert's contour over arc and chord).
static STRADDLING: (Vec3, Vec3, f32) = (Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.0, -1.0, 0.3), 0.5);
/// The same, its radius a twentieth of the distance (the Gauss rule on the
/// smaller segment).
static STRADDLING_SMALL: (Vec3, Vec3, f32) =
    (Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.0, -1.0, 0.3), 0.05);
/// The published centred unit square at height 1 (F = 0.2394564705).
static QUAD: [Vec3; 4] = [
    Vec3::new(-0.5, -0.5, 1.0),
    Vec3::new(-0.5, 0.5, 1.0),
    Vec3::new(0.5, 0.5, 1.0),
    Vec3::new(0.5, -0.5, 1.0),
];
/// The published square half below the tangent plane (F = 0.0278553824).
static CLIPPED: [Vec3; 4] = [
    Vec3::new(-0.5, 1.0, -0.5),
    Vec3::new(0.5, 1.0, -0.5),
    Vec3::new(0.5, 1.0, 0.5),
    Vec3::new(-0.5, 1.0, 0.5),
];

/// Runs `f` between the markers, its inputs and result opaque to the
/// optimiser so that nothing moves across them.
#[inline(always)]
fn measure<A: Copy, R>(name: &str, a: A, f: impl FnOnce(A) -> R) {
    hprintln!("ICOUNT {}", name);
    icount_start();
    let r = f(black_box(a));
    black_box(r);
    icount_stop();
}

#[entry]
fn main() -> ! {
    let (o, z, above, down) = (input(&O), input(&Z), input(&ABOVE), input(&DOWN));
    let area = input(&DISK_AREA);
    let (quad, clipped) = (input(&QUAD), input(&CLIPPED));
    let (front, straddling, small) = (input(&FRONT), input(&STRADDLING), input(&STRADDLING_SMALL));

    measure("calibration", (o, z, above, down), |_| 0.0_f32);
    measure("kernel", (o, z, above, down), |(o, z, a, d)| {
        point_to_point(o, z, a, d)
    });
    measure("disk", (o, z, above, down), |(o, z, a, d)| {
        point_to_disk(o, z, a, d, area)
    });
    measure("quad", (o, z, quad), |(o, z, q)| point_to_polygon(o, z, &q));
    measure("clipped quad", (o, z, clipped), |(o, z, q)| {
        point_to_polygon(o, z, &q)
    });
    measure(
        "quad as disks, 2 subdivisions (8 disks)",
        (o, z, quad),
        |(o, z, q)| point_to_polygon_disks(o, z, &q, 2, &mut Unoccluded),
    );
    for (name, (c, m, r)) in [
        ("exact front", front),
        ("exact straddling", straddling),
        ("exact straddling small", small),
    ] {
        measure(name, (o, z, c, m, r), |(o, z, c, m, r)| {
            point_to_disk_exact(o, z, c, m, r)
        });
    }
    #[cfg(feature = "fast")]
    {
        use formfactor::fast;
        measure("fast kernel", (o, z, above, down), |(o, z, a, d)| {
            fast::point_to_point(o, z, a, d)
        });
        measure("fast disk", (o, z, above, down), |(o, z, a, d)| {
            fast::point_to_disk(o, z, a, d, area)
        });
        measure("fast quad", (o, z, quad), |(o, z, q)| {
            fast::point_to_polygon(o, z, &q)
        });
        measure("fast clipped quad", (o, z, clipped), |(o, z, q)| {
            fast::point_to_polygon(o, z, &q)
        });
        measure(
            "fast quad as disks, 2 subdivisions (8 disks)",
            (o, z, quad),
            |(o, z, q)| fast::point_to_polygon_disks(o, z, &q, 2, &mut Unoccluded),
        );
    }
    hprintln!("ICOUNT end");
    debug::exit(debug::EXIT_SUCCESS);
    loop {
        core::hint::spin_loop();
    }
}

#[panic_handler]
fn panic(info: &core::panic::PanicInfo) -> ! {
    hprintln!("PANIC {}", info);
    debug::exit(debug::EXIT_FAILURE);
    loop {
        core::hint::spin_loop();
    }
}
