v = meson.project_version().split('.')
isocast_version_h = configure_file(
  input: 'isocast_version.h.in',
  output: 'isocast_version.h',
  configuration: {
    'ISOCAST_VERSION_MAJOR': v[0], 'ISOCAST_VERSION_MINOR': v[1],
    'ISOCAST_VERSION_PATCH': v[2], 'ISOCAST_VERSION': meson.project_version(),
  },
  install: true,
  install_dir: get_option('includedir') / 'isocast')
