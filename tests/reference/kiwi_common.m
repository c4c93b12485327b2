% Shared by the reference scripts: an independent parameter reader, and
% the Kiwi model built from docs/model.md by a route of its own: J from the
% rolling constraint with the frame vectors, T4 as a numerical inverse, the
% mechanics by a general solve.
1;

function p = read_params(path)
  fid = fopen(path, 'r');
  text = fread(fid, Inf, 'char=>char')';
  fclose(fid);
  if numel(text) >= 3 && all(double(text(1:3)) == [239 187 191]), text = text(4:end); end
  lines = strsplit(strrep(text, "\r", ''), "\n");
  p = struct('n_2', 1); header = false;
  for k = 1:numel(lines)
    line = strtrim(lines{k});
    if isempty(line) || line(1) == '#', continue; end
    if ~header, header = true; continue; end
    f = strsplit(line, ',');
    value = str2double(strtrim(f{2})); unit = strtrim(f{3});
    if strcmp(unit, 'deg'), value = value * pi / 180; end
    if strcmp(unit, 'V/rpm'), value = value * 60 / (2 * pi); end
    p.(strtrim(f{1})) = value;
  end
end

function [A, B, C, D] = kiwi_matrices(p)
  theta = [p.beta, pi, -p.beta];
  J = zeros(3);
  for i = 1:3
    J(i, :) = -[-sin(theta(i)), cos(theta(i)), p.l] / p.r;
  end
  T4 = inv(J);
  M = T4' * diag([p.m_r, p.m_r, p.m_r * p.R_r^2 / 2]) * T4;
  n = p.n_1 * p.n_2;
  L = [p.L_1 p.L_2 p.L_3]; R = [p.R_1 p.R_2 p.R_3];
  kt = [p.kt_1 p.kt_2 p.kt_3]; ke = [p.ke_1 p.ke_2 p.ke_3];
  Mt = diag([p.Theta_1 p.Theta_2 p.Theta_3]) + n * M;
  A = [zeros(3), eye(3), zeros(3);
       zeros(3), -(Mt \ diag([p.B_1 p.B_2 p.B_3])), Mt \ diag(kt);
       zeros(3), diag(-ke ./ (n * L)), diag(-R ./ L)];
  B = [zeros(6, 3); diag(1 ./ L)];
  C = [eye(9); zeros(3), T4, zeros(3)];
  D = zeros(12, 3);
end

% the same as an ss object (needs: pkg load control)
function sys = kiwi_ss(p)
  [A, B, C, D] = kiwi_matrices(p);
  sys = ss(A, B, C, D);
end

% C initialisers: values as they come, and a matrix row by row
function write_array(fid, name, X)
  fprintf(fid, '    .%s = {', name);
  fprintf(fid, '%.17g, ', X(1:end-1));
  fprintf(fid, '%.17g},\n', X(end));
end

function write_matrix(fid, name, X)
  write_array(fid, name, reshape(X', 1, []));
end
