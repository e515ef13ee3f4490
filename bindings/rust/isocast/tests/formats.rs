//! Volume::load / load_with and file_info: a NIfTI-1 and a MetaImage file
//! written byte by byte here, the load options, and errors.
mod common;
use common::TempFile;
use isocast::*;

const DIMS: [u32; 3] = [5, 4, 3];

fn count() -> usize {
    (DIMS[0] * DIMS[1] * DIMS[2]) as usize
}

/// A little-endian .nii of u16 samples i * 3, with an sform that flips z.
fn nifti(path: &std::path::Path) {
    let mut h = vec![0u8; 352];
    h[0..4].copy_from_slice(&348i32.to_le_bytes());
    let dim: [i16; 8] = [3, DIMS[0] as i16, DIMS[1] as i16, DIMS[2] as i16, 1, 1, 1, 1];
    for (k, d) in dim.iter().enumerate() {
        h[40 + 2 * k..42 + 2 * k].copy_from_slice(&d.to_le_bytes());
    }
    h[70..72].copy_from_slice(&512i16.to_le_bytes()); // DT_UINT16
    h[72..74].copy_from_slice(&16i16.to_le_bytes());
    for k in 0..8 {
        h[76 + 4 * k..80 + 4 * k].copy_from_slice(&1f32.to_le_bytes());
    }
    h[108..112].copy_from_slice(&352f32.to_le_bytes());
    h[254..256].copy_from_slice(&1i16.to_le_bytes()); // sform_code
    let srow: [f32; 12] = [0.5, 0., 0., 1., 0., 0.5, 0., 2., 0., 0., -2., 3.];
    for (k, v) in srow.iter().enumerate() {
        h[280 + 4 * k..284 + 4 * k].copy_from_slice(&v.to_le_bytes());
    }
    h[344..348].copy_from_slice(b"n+1\0");
    for i in 0..count() {
        h.extend_from_slice(&((i * 3) as u16).to_le_bytes());
    }
    std::fs::write(path, h).unwrap();
}

#[test]
fn nifti_loads_with_flipped_axis() {
    let f = TempFile::new("a.nii");
    nifti(&f.0);
    let v = Volume::load(&f.0).unwrap();
    let info = v.info();
    assert_eq!(info.dims, DIMS);
    assert_eq!(info.scalar_type, Some(ScalarType::U16));
    assert_eq!(info.spacing, [0.5, 0.5, 2.0]);
    assert_eq!(info.origin, [1.0, 2.0, 3.0 - 2.0 * 2.0]);
    let fi = v.file_info();
    assert_eq!(fi.format, Some(FileFormat::Nifti));
    assert_eq!(fi.flags, VolumeFlags::AXES_FLIPPED);
    assert!(fi.flags.contains(VolumeFlags::AXES_FLIPPED) && !fi.flags.contains(VolumeFlags::VALUES_SCALED));
    // z reversed: volume (x, y, z) is file (x, y, 2 - z)
    let (nx, ny) = (DIMS[0], DIMS[1]);
    for z in 0..DIMS[2] {
        let fz = DIMS[2] - 1 - z;
        assert_eq!(v.value(1, 2, z).unwrap(), (3 * (1 + nx * (2 + ny * fz))) as f64);
    }
}

#[test]
fn metaimage_and_options() {
    let dir = common::temp_path("mha-dir");
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    let data: Vec<u8> = (0..count() as u8).collect();
    std::fs::write(dir.join("sub/d.raw"), &data).unwrap();
    let header = format!(
        "ObjectType = Image\nNDims = 3\nDimSize = {} {} {}\nElementType = MET_UCHAR\nElementDataFile = sub/d.raw\n",
        DIMS[0], DIMS[1], DIMS[2]
    );
    std::fs::write(dir.join("a.mhd"), &header).unwrap();
    let confined = LoadOptions { confine_data_files: true, ..Default::default() };
    let v = Volume::load_with(dir.join("a.mhd"), &confined).unwrap();
    assert_eq!(v.file_info().format, Some(FileFormat::MetaImage));
    assert!(v.file_info().flags.is_empty());
    assert_eq!(v.value(4, 3, 2).unwrap(), (count() - 1) as f64);
    // ".." leads out of the header's directory: refused when confined only
    let up_name = format!("{}-up.raw", dir.file_name().unwrap().to_string_lossy());
    let up_path = dir.parent().unwrap().join(&up_name);
    std::fs::write(dir.join("up.mhd"), header.replace("sub/d.raw", &format!("../{up_name}"))).unwrap();
    std::fs::write(&up_path, &data).unwrap();
    assert!(Volume::load(dir.join("up.mhd")).is_ok());
    let e = Volume::load_with(dir.join("up.mhd"), &confined).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Io);
    assert!(e.message.contains(".."), "{}", e.message);
    // an explicit format is not second-guessed
    let as_nrrd = LoadOptions { format: Some(FileFormat::Nrrd), ..Default::default() };
    assert_eq!(Volume::load_with(dir.join("a.mhd"), &as_nrrd).unwrap_err().kind(), ErrorKind::Format);
    let as_raw = LoadOptions { format: Some(FileFormat::Raw), ..Default::default() };
    assert_eq!(Volume::load_with(dir.join("a.mhd"), &as_raw).unwrap_err().kind(), ErrorKind::InvalidArgument);
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_file(&up_path);
}

#[test]
fn errors_and_other_volumes() {
    let f = TempFile::new("junk.dat");
    std::fs::write(&f.0, b"nothing to see").unwrap();
    assert_eq!(Volume::load(&f.0).unwrap_err().kind(), ErrorKind::Unsupported);
    assert_eq!(Volume::load("/nonexistent/isocast/x.nii").unwrap_err().kind(), ErrorKind::Io);
    let g = Volume::generate(Generator::Sphere, [8, 8, 8], 0).unwrap();
    assert_eq!(g.file_info(), FileInfo { format: None, flags: VolumeFlags(0) });
    assert_eq!(FileFormat::from_raw(sys::ISOCAST_FORMAT_AUTO), None);
    for f in FileFormat::ALL {
        assert_eq!(FileFormat::from_raw(f.raw()), Some(*f));
    }
}
