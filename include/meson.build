subdir('fracdamp')

# '.' serves <fracdamp/...> from the source tree and, for the generated
# version.h, from the build tree; 'fracdamp' lets the public headers'
# own #include "version.h" find the generated file in the build tree.
fd_public_inc = include_directories('.', 'fracdamp')
