% SPDX-License-Identifier: MIT
% Octave half of tests/golden/generate_filter.py: Octave's own butter + filtfilt on the
% golden signal. Called by the Python generator as
%
%   octave --no-gui --quiet tests/golden/generate_filter_octave.m SIGNAL.txt OUT.txt
%
% SIGNAL.txt holds the samples, one per line. OUT.txt receives one line per design below:
% the filtfilt output, 17 significant digits, space separated.
pkg load signal
args = argv();
x = load(args{1});
out = fopen(args{2}, 'w');
designs = {
  @() butter(4, 6 / 50),
  @() butter(3, 10 / 50),
  @() butter(2, 2 / 50, 'high'),
};
for d = 1:numel(designs)
  [b, a] = designs{d}();
  y = filtfilt(b, a, x);
  fprintf(out, '%.17g ', y);
  fprintf(out, '\n');
end
fclose(out);
