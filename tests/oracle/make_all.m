## make_all.m: regenerate every reference file in tests/oracle/data.
## Usage:  cd tests/oracle && octave --no-gui make_all.m
## Needs GNU Octave (tested 7.3.0) and its control package (tested 3.4.0).
here = fileparts (mfilename ("fullpath"));
if (isempty (here))
  here = pwd ();
endif
addpath (here);
addpath (fullfile (here, "lib"));
pkg load control
model_reference ();
design_reference ();
response_reference ();
generic_reference ();
zeros_reference ();
hinf_reference ();
printf ("make_all: done\n");
