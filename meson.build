project('libfracdamp', 'c',
  version: '1.1.0',
  license: 'MIT',
  meson_version: '>=1.0.0',
  default_options: [
    'c_std=c11',
    'warning_level=3',
    'default_library=both',
    'buildtype=debugoptimized',
  ],
)

# The soname changes only on an incompatible ABI change (docs/abi.md).
fd_soversion = '1'
fd_version = meson.project_version()
fd_version_parts = fd_version.split('.')

cc = meson.get_compiler('c')
have_cpp = add_languages('cpp', required: false, native: false)

m_dep = cc.find_library('m', required: false)
threads_dep = dependency('threads')

add_project_arguments(
  cc.get_supported_arguments(['-Wshadow', '-Wstrict-prototypes', '-Wmissing-prototypes',
                              '-Wconversion', '-Wno-sign-conversion', '-Wvla']),
  language: 'c')
# Every fused multiply-add is written out (fma() in the kernels): the compiler
# may not fuse others, or the kernels for different instruction sets (and
# lane widths) would round differently. GCC's ISO mode already does not;
# Clang fuses within an expression unless told.
add_project_arguments(cc.get_supported_arguments(['-ffp-contract=off']), language: 'c')

if get_option('fuzz')
  if cc.get_id() != 'clang'
    error('-Dfuzz=true needs clang: the targets use libFuzzer')
  endif
  # Coverage for libFuzzer everywhere; a sanitizer finding is a crash.
  add_project_arguments('-fsanitize=fuzzer-no-link', '-fno-sanitize-recover=all',
                        language: 'c')
endif

subdir('include')
subdir('lib')
subdir('docs')
subdir('python')

fracdamp_dep = declare_dependency(
  link_with: libfracdamp,
  include_directories: fd_public_inc,
  dependencies: [m_dep, threads_dep],
)
meson.override_dependency('fracdamp', fracdamp_dep)

# Debian's lapack.pc omits the Fortran runtime LAPACK needs when linked
# statically; name it for static consumers where the compiler has it.
fortran_private = []
foreach rt : ['gfortran', 'quadmath']
  if cc.find_library(rt, required: false).found()
    fortran_private += '-l' + rt
  endif
endforeach

pkg = import('pkgconfig')
pkg.generate(libfracdamp,
  name: 'fracdamp',
  filebase: 'fracdamp',
  description: 'Oscillators with fractional-derivative damping: Maxwell-bank and Grunwald-Letnikov operators',
  url: 'https://example.invalid/libfracdamp',
  libraries_private: [m_dep, threads_dep] + fortran_private,
)

# The CMake package: find_package(fracdamp 1.1) and fracdamp::fracdamp.
cmake = import('cmake')
cmake_dir = get_option('libdir') / 'cmake' / 'fracdamp'
cmake_conf = configuration_data()
cmake_conf.set('LIBDIR', get_option('libdir'))
cmake_conf.set('INCLUDEDIR', get_option('includedir'))
cmake_conf.set('VERSION', meson.project_version())
cmake_conf.set('FORTRAN_PRIVATE', ';'.join(fortran_private).replace('-l', ''))
cmake.configure_package_config_file(
  name: 'fracdamp',
  input: 'lib/cmake/fracdampConfig.cmake.in',
  configuration: cmake_conf,
  install_dir: cmake_dir,
)
cmake.write_basic_package_version_file(
  name: 'fracdamp',
  version: meson.project_version(),
  compatibility: 'SameMajorVersion',
  install_dir: cmake_dir,
)

# As a subproject of another project, our tests and examples stay out of
# its build (and CMocka out of its dependencies) unless asked for.
build_examples = get_option('examples') == 'true' or (get_option('examples') == 'auto' and not meson.is_subproject())
build_tests = get_option('tests') == 'true' or (get_option('tests') == 'auto' and not meson.is_subproject())
if build_examples
  subdir('examples')
endif
if build_tests
  subdir('tests')
endif
if get_option('fuzz')
  subdir('tests/fuzz')
endif

summary({
  'version': fd_version,
  'soversion': fd_soversion,
  'C++ header test': have_cpp,
  'tests': build_tests,
  'examples': build_examples,
  'fuzz targets': get_option('fuzz'),
  'Python package': fracdamp_python_installed,
  'rpath of the programs': fd_install_rpath == '' ? 'none (a system dir, or -Drpath=false)' : fd_install_rpath,
}, section: 'libfracdamp')
if fracdamp_python_installed
  # For this interpreter only: another Python does not search this dir and
  # may lack NumPy (-Dpython_interpreter=... picks another; docs/python.md).
  summary({
    'interpreter': fracdamp_python.full_path(),
    'installed into': fracdamp_python_dir,
    'NumPy': fracdamp_python_numpy,
  }, section: 'Python package')
endif
