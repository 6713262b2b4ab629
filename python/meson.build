# The fracdamp Python package (docs/python.md): pure Python over the C ABI
# with ctypes, installed into the prefix's site-packages. The interpreter
# is the one meson itself runs on (Debian's python3 under Debian's meson,
# where python3-numpy installs), or a machine file's `python` entry.
fracdamp_python_sources = files(
  'fracdamp/__init__.py',
  'fracdamp/_barriers.py',
  'fracdamp/_errors.py',
  'fracdamp/_handles.py',
  'fracdamp/_interrupt.py',
  'fracdamp/_lib.py',
  'fracdamp/_model.py',
  'fracdamp/_options.py',
  'fracdamp/_specs.py',
  'fracdamp/ensemble.py',
  'fracdamp/frac.py',
  'fracdamp/moments.py',
  'fracdamp/sample.py',
)
python_opt = get_option('python')
# As a subproject the package is installed only when asked for.
if meson.is_subproject() and python_opt.auto()
  python_opt = python_opt.disable_auto_if(true)
endif
fracdamp_python = import('python').find_installation(required: python_opt)
if fracdamp_python.found()
  python_conf = configuration_data()
  python_conf.set('PACKAGE_DIR', fracdamp_python.get_install_dir(pure: true, subdir: 'fracdamp'))
  python_conf.set('LIBRARY', get_option('prefix') / get_option('libdir') / 'libfracdamp.so.' + fd_soversion)
  configure_file(input: 'fracdamp/_config.py.in', output: '_config.py',
    configuration: python_conf,
    install_dir: fracdamp_python.get_install_dir(pure: true, subdir: 'fracdamp'))
  fracdamp_python.install_sources(fracdamp_python_sources, subdir: 'fracdamp', pure: true)
endif
