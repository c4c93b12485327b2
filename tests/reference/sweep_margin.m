% Golden margins of the sweep's margin metric (tests/test_sweep.c): the
% Robotino 2 of params/robotino.csv with its speed loop kp 0.5, ki 0.4 (a
% PI per motor on the motor-shaft speed dphi_i / n), loop 1's margins with
% loops 2 and 3 closed, by Octave's own feedback and margin.
% Run from tests/reference: octave --no-gui sweep_margin.m
pkg load control
source('kiwi_common.m');
p = read_params('../../params/robotino.csv');
[A, B, C, D] = kiwi_matrices(p);
n = p.n_1 * p.n_2;
G = ss(A, B, C(4:6, :) / n, zeros(3));
pi1 = tf([0.5 0.4], [1 0]);
K = append(pi1, pi1, pi1);
L = G * K;
% loops 2 and 3 closed (unity negative feedback), loop 1 open
L1 = feedback(L, eye(2), [2 3], [2 3]);
L1 = minreal(ss(L1(1, 1)), 1e-9);
[gm, pm, wg, wp] = margin(L1);
printf('gain margin %.17g (dB %.17g) at %.17g\n', gm, 20 * log10(gm), wg);
printf('phase margin %.17g deg at %.17g rad/s, delay %.17g s\n', pm, wp, pm * pi / 180 / wp);
