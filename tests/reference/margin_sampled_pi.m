% The golden margins of test_margin.c's sampled_pi_loop: the Ethon's wheel 1
% under a PI (kp, ki = 10 kp) per wheel, sampled by zoh at 1 ms, channel
% u_1 -> dphi_1. Octave's own margin() gets this loop wrong (phase margin
% 180 deg with no crossover for kp = 100 and 1000, where |L| plainly crosses
% 1), so the crossover is found here from Octave's freqresp by fzero on
% |L| - 1, and the gain margin is Octave's (at the Nyquist frequency).
%   octave-cli tests/reference/margin_sampled_pi.m       (from the root)
pkg load control
source('tests/reference/kiwi_common.m');
p = read_params('params/ethon.csv');
G = kiwi_ss(p);
for kp = [100 1000 3000]
  PI = ss(zeros(3), eye(3), 10 * kp * eye(3), kp * eye(3));
  L = c2d(G * PI, 1e-3, 'zoh')(4, 1);
  at = @(w) squeeze(freqresp(L, w));
  w = logspace(-1, log10(pi / 1e-3), 20000);
  H = at(w);
  k = find(abs(H(1:end-1)) > 1 & abs(H(2:end)) <= 1, 1);
  wc = fzero(@(x) abs(at(x)) - 1, [w(k) w(k + 1)], optimset('TolX', 1e-14));
  pm = 180 + angle(at(wc)) * 180 / pi;
  gm = margin(L);
  printf('kp %g: {%.17g, %.17g, %.17g, %.17g, %.17g}\n', kp, gm, pi / 1e-3, ...
         pm, wc, pm * pi / 180 / wc);
end
