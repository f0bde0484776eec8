% SPDX-License-Identifier: MIT
% Reference values from GNU Octave interp1(..., 'pchip') and interp1(..., 'linear') for
% tests/interp_hermite_test.cpp. Not part of the build; the Python generator runs it as
%
%   octave --no-gui --quiet tests/golden/generate_interp_octave.m INPUT
%
% where INPUT holds the data sets (the format of generate_interp_boost.cpp, 1-D part only),
% and splices the printed C++ arrays into tests/golden/interp_hermite_golden.hpp.
1;
function print_array(name, v)
  printf('inline constexpr double %s[] = {', name);
  for i = 1:numel(v)
    if i > 1, printf(','); end
    if mod(i - 1, 4) == 0, printf('\n    '); else, printf(' '); end
    printf('%.17g', v(i));
  end
  printf('};\n');
end

args = argv();
numbers = textread(args{1}, '%s');
position = 1;
sets = str2double(numbers{position}); position += 1;
for k = 1:sets
  name = numbers{position};
  n = str2double(numbers{position + 1});
  m = str2double(numbers{position + 2});
  position += 3;
  t = str2double(numbers(position:position + n - 1)); position += n;
  x = str2double(numbers(position:position + n - 1)); position += n;
  p = str2double(numbers(position:position + m - 1)); position += m;
  print_array([name '_octave_pchip_value'], interp1(t, x, p, 'pchip'));
  print_array([name '_octave_linear_value'], interp1(t, x, p, 'linear'));
end
