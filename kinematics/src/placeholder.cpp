namespace arcsym {}
