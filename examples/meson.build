# Each example is a tutorial built with the library; its output is compared
# with a committed golden file (tests/check-golden.sh) so it cannot rot.
examples = {
  'frac_signal': 'frac_signal.c',
  'frac_accuracy': 'frac_accuracy.c',
  'duffing_methods': 'duffing_methods.c',
  'ensemble_variance': 'ensemble_variance.c',
  'accuracy_study': 'accuracy_study.c',
  'ground_motion': 'ground_motion.c',
  'frame_response': 'frame_response.c',
  'quarter_car': 'quarter_car.c',
  'ensemble_api': 'ensemble_api.c',
  'user_system': 'user_system.c',
  'rare_events': 'rare_events.c',
}
example_exes = {}
foreach name, source : examples
  example_exes += {name: executable(name, source, dependencies: fracdamp_dep)}
endforeach
