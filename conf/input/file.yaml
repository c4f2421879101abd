# A CSV with columns t,u1,u2; each row's action holds from its t until the next row's.
_target_: fishrl.inputs.FileInput
path: ???          # e.g. input.path=U.csv
