//! Index::intersect: ray queries without a renderer.
use isocast::{Accuracy, Generator, Index, Precision, QueryOptions, Ray, RayHit, Volume};

#[test]
fn rays_through_a_sphere() {
    let v = Volume::generate(Generator::Sphere, [33, 33, 33], 0).unwrap();
    let x = Index::new(&v).unwrap();
    let rays: Vec<Ray> = (0..40)
        .map(|i| Ray {
            org: [-5.0, 11.0 + 10.0 * i as f64 / 39.0, 16.3],
            dir: [1.0, 0.0, 0.0],
            tnear: 0.0,
            tfar: f64::INFINITY,
        })
        .collect();
    let mut hits = vec![RayHit::default(); rays.len()];
    let mut opts = QueryOptions::new(0.0);
    opts.accuracy = Some(Accuracy::Exact);
    opts.precision = Some(Precision::Double);
    x.intersect(&opts, &rays, &mut hits).unwrap();
    for (r, h) in rays.iter().zip(&hits) {
        let (dy, dz) = (r.org[1] - 16.0, r.org[2] - 16.0);
        let want = 5.0 + 16.0 - (11.2f64 * 11.2 - dy * dy - dz * dz).sqrt();
        assert!((h.t - want).abs() < 0.05, "t {} want {}", h.t, want);
        assert!(h.cell < 32 * 32 * 32);
        assert!(h.normal[0] < -0.5);
    }
    // hits must be as long as rays
    assert!(x.intersect(&opts, &rays, &mut hits[..3]).is_err());
    // occlusion agrees; a range that stops short finds nothing
    opts.any_hit = true;
    let mut any = vec![RayHit::default(); rays.len()];
    x.intersect(&opts, &rays, &mut any).unwrap();
    assert!(any.iter().all(|h| h.t.is_finite() && h.normal == [0.0; 3]));
    let short: Vec<Ray> = rays.iter().zip(&hits).map(|(r, h)| Ray { tfar: h.t - 0.1, ..*r }).collect();
    x.intersect(&opts, &short, &mut any).unwrap();
    assert!(any.iter().all(|h| h.t.is_infinite() && h.cell == u64::MAX));
}
