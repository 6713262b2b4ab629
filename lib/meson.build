fd_map = files('fracdamp.map')

fd_sources = files(
  'core/alloc.c',
  'core/status.c',
  'core/version.c',
  'frac/frac.c',
  'frac/gl.c',
  'frac/maxwell.c',
)

libfracdamp = library('fracdamp', fd_sources,
  version: fd_version,
  soversion: fd_soversion,
  include_directories: fd_public_inc,
  c_args: ['-DFD_BUILDING_LIBRARY'],
  gnu_symbol_visibility: 'hidden',
  link_args: ['-Wl,--version-script=' + (meson.current_source_dir() / 'fracdamp.map')],
  link_depends: fd_map,
  dependencies: m_dep,
  install: true,
)
