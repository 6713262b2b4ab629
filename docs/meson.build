# The API reference (HTML), built on request: ninja -C build docs.
doxygen = find_program('doxygen', required: false)
if doxygen.found()
  doxy_conf = configuration_data()
  doxy_conf.set('SRCDIR', meson.project_source_root())
  doxy_conf.set('OUTDIR', meson.current_build_dir())
  doxy_conf.set('VERSION', meson.project_version())
  doxy_conf.set('HTML', 'YES')
  doxy_conf.set('XML', 'NO')
  doxyfile = configure_file(input: 'Doxyfile.in', output: 'Doxyfile', configuration: doxy_conf)
  run_target('docs', command: [doxygen, doxyfile])
endif

subdir('man')
