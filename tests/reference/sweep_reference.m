% Golden values of the sweep's built-in metrics (tests/test_sweep.c): the
% Robotino 2 of params/robotino.csv with R_1 in {5, 7} ohm and n_2 in
% {1/16, 1/32}, the model built by kiwi_common.m's own route, the metrics
% from their definitions in src/sweep/metrics.c on a step response 100
% times finer (200001 samples of the exact zero-order-hold recursion).
% Run from tests/reference: octave --no-gui sweep_reference.m
source('kiwi_common.m');
base = read_params('../../params/robotino.csv');
R1 = [5, 7]; n2 = [0.0625, 0.03125];
for a = 1:2
  for b = 1:2
    p = base; p.R_1 = R1(a); p.n_2 = n2(b);
    [A, B, C, D] = kiwi_matrices(p);
    s = eig(A);
    s = s(abs(s) > 1e-9 * max(abs(s)));
    poles = [max(real(s)), min(real(s)), min(-real(s) ./ abs(s))];
    % the speeds and currents (the wheel angles feed nothing back)
    A6 = A(4:9, 4:9); B6 = B(4:9, 1); C6 = C(:, 4:9);
    x_ss = -A6 \ B6;
    y_ss = C6 * x_ss;
    steady = y_ss([4 5 6 10 11 12])';
    N = 200000; dt = 10 / -poles(1) / N;
    E = expm([A6, B6; zeros(1, 7)] * dt);
    Ad = E(1:6, 1:6); Bd = E(1:6, 7);
    x = zeros(6, 1); w = zeros(1, N + 1); cur = zeros(1, N + 1);
    for k = 1:N + 1
      w(k) = x(1) / y_ss(4); cur(k) = abs(x(4));
      x = Ad * x + Bd;
    end
    cross = @(k, level) dt * ((k - 2) + (level - w(k - 1)) / (w(k) - w(k - 1)));
    k10 = find(w >= 0.1, 1); k90 = find(w >= 0.9, 1);
    rise = cross(k90, 0.9) - cross(k10, 0.1);
    last = find(abs(w - 1) > 0.02, 1, 'last');
    if w(last) > 1, level = 1.02; else level = 0.98; end
    settling = cross(last + 1, level);
    overshoot = 100 * max(0, max(w) - 1);
    row = [poles, y_ss(4), rise, settling, overshoot, max(cur), steady];
    printf('    {%.17g, %.17g,\n     {', R1(a), n2(b));
    printf('%.17g, ', row(1:end-1)); printf('%.17g}},\n', row(end));
  end
end
