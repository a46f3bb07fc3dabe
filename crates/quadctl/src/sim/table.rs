//! A row sink that writes the rows a trace file holds straight into a column-major table
//! ([`ColumnWriter`]): what Python's `quadctl.run` fills its numpy arrays with while the run
//! goes, so that no `Vec<TraceRow>` is kept and no second pass transposes it.

use super::columns::TraceColumns;
use super::sink::RowSink;
use super::trace::TraceRow;
use std::mem::MaybeUninit;

/// Rows gathered before they are written into the table, column after column: 256 rows of
/// ~50 values (~100 kB) stay in the cache while each column's 2 kB run is written.
const BLOCK_ROWS: usize = 256;

/// Why a [`ColumnWriter`] cannot be made.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("a table of {columns} columns × {rows} rows needs {want} slots, not {got}")]
pub struct TableSizeError {
    /// Columns asked for.
    pub columns: usize,
    /// Rows per column asked for.
    pub rows: usize,
    /// `columns × rows`.
    pub want: usize,
    /// The slots the table has.
    pub got: usize,
}

/// Writes the rows whose step is a multiple of `every`, and the last row pushed (the rows
/// [`crate::sim::Trace::logged_rows`] gives, and [`crate::sim::ThinnedRows`] keeps), into
/// `table`: column `c` of [`TraceColumns`] is `table[c·rows .. (c+1)·rows]`, row `i` of the
/// trace at offset `i` in each column. Pushing allocates nothing. Rows beyond `rows` are
/// dropped ([`ColumnWriter::rows_for`] gives the exact count of a run that completes).
#[derive(Debug)]
pub struct ColumnWriter<'a> {
    columns: TraceColumns,
    every: u64,
    /// Rows per column of `table`.
    rows: usize,
    table: &'a mut [MaybeUninit<f64>],
    /// [`BLOCK_ROWS`] rows of values, row after row; the first `held` are not yet in `table`.
    block: Vec<f64>,
    /// Rows in `block`.
    held: usize,
    /// Rows already in `table`.
    written: usize,
    /// The last row pushed, if its step is not a multiple of `every` (it is written last).
    pending: Option<TraceRow>,
    /// Rows that did not fit.
    dropped: u64,
}

impl<'a> ColumnWriter<'a> {
    /// The number of rows a trace file holds for a completed run of `steps` plant steps
    /// (rows k = 0 … steps) with `log_every = every` (0 counts as 1): the multiples of
    /// `every`, and row `steps` if it is not one.
    pub fn rows_for(steps: u64, every: u64) -> usize {
        let every = every.max(1);
        (steps / every).saturating_add(1 + u64::from(!steps.is_multiple_of(every))) as usize
    }

    /// A writer of `columns` into `table`, `rows` rows per column, keeping every `every`-th
    /// step (0 counts as 1) and the last.
    ///
    /// # Errors
    /// [`TableSizeError`] if `table` does not have `columns.len() × rows` slots.
    pub fn new(
        columns: TraceColumns,
        every: u64,
        rows: usize,
        table: &'a mut [MaybeUninit<f64>],
    ) -> Result<Self, TableSizeError> {
        let want = columns.len().checked_mul(rows);
        if want != Some(table.len()) {
            return Err(TableSizeError {
                columns: columns.len(),
                rows,
                want: want.unwrap_or(usize::MAX),
                got: table.len(),
            });
        }
        let block = vec![0.0; BLOCK_ROWS * columns.len()];
        let writer = Self {
            columns,
            every: every.max(1),
            rows,
            table,
            block,
            held: 0,
            written: 0,
            pending: None,
            dropped: 0,
        };
        writer.prefetch_next_block();
        Ok(writer)
    }

    /// Writes the rows still held (the pending last row included) and returns the number of
    /// rows in the table, and the number of rows dropped because the table was full. Slots
    /// past the rows written are left as they were.
    pub fn finish(mut self) -> (usize, u64) {
        if let Some(row) = self.pending.take() {
            self.add(&row);
        }
        self.flush();
        (self.written, self.dropped)
    }

    /// Adds a kept row to the block (or drops it when the table is full).
    fn add(&mut self, row: &TraceRow) {
        let width = self.columns.len();
        if self.written + self.held >= self.rows || width == 0 {
            self.dropped += u64::from(width > 0);
            return;
        }
        let at = self.held * width;
        self.columns.fill_row(row, &mut self.block[at..at + width]);
        self.held += 1;
        if self.held == BLOCK_ROWS {
            self.flush();
        }
    }

    /// Writes the rows of the block into the table, column after column.
    fn flush(&mut self) {
        let width = self.columns.len();
        if width == 0 || self.held == 0 {
            return;
        }
        let (start, count) = (self.written, self.held);
        for (c, column) in self.table.chunks_exact_mut(self.rows).enumerate() {
            for (slot, row) in column[start..start + count]
                .iter_mut()
                .zip(self.block.chunks_exact(width))
            {
                slot.write(row[c]);
            }
        }
        self.written += count;
        self.held = 0;
        self.prefetch_next_block();
    }

    /// Asks the cache for the table slots of the next block, column by column, while the
    /// simulator computes its rows: 36 column runs defeat the hardware prefetcher, and a store
    /// that misses the cache waits for its line (measured on `circle`: the table's writes cost
    /// about half as much with the lines already fetched).
    fn prefetch_next_block(&self) {
        #[cfg(target_arch = "x86_64")]
        {
            use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
            let (from, to) = (self.written, (self.written + BLOCK_ROWS).min(self.rows));
            if from >= to {
                return;
            }
            // One request per 64-byte line (8 values).
            for column in self.table.chunks_exact(self.rows) {
                for slot in column[from..to].iter().step_by(8) {
                    // SAFETY: a prefetch only hints the cache; it never faults or changes
                    // memory, and the address is inside the table anyway.
                    unsafe {
                        _mm_prefetch::<_MM_HINT_T0>((slot as *const MaybeUninit<f64>).cast())
                    };
                }
            }
        }
    }
}

impl RowSink for ColumnWriter<'_> {
    fn push(&mut self, row: &TraceRow) {
        if row.step.is_multiple_of(self.every) {
            self.pending = None;
            self.add(row);
        } else {
            self.pending = Some(*row);
        }
    }
}

#[cfg(all(test, feature = "serde"))]
mod tests {
    use super::*;
    use crate::scenario::Scenario;
    use crate::sim::{ColumnGroup, Trace, BASE_COLUMNS};

    /// The trace of a circle of `n` steps, its values different from row to row.
    fn trace(n: u64) -> Trace {
        let mut s: Scenario =
            toml::from_str(include_str!("../../../../scenarios/circle.toml")).unwrap();
        s.duration_s = n as f64 * 0.001;
        let trace = s.build().unwrap().run().trace;
        assert_eq!(trace.rows.len() as u64, n + 1);
        trace
    }

    /// Column after column, the values of the logged rows, read through `extend_row` one row
    /// at a time.
    fn expected(rows: &[TraceRow], columns: &TraceColumns, every: u64) -> Vec<Vec<f64>> {
        let trace = Trace {
            rows: rows.to_vec(),
            plant_step: 0.001,
        };
        let rows: Vec<Vec<f64>> = trace
            .logged_rows(every)
            .map(|r| {
                let mut v = Vec::new();
                columns.extend_row(r, &mut v);
                v
            })
            .collect();
        (0..columns.len())
            .map(|c| rows.iter().map(|r| r[c]).collect())
            .collect()
    }

    /// Pushes `rows` through a writer of `capacity` rows per column; returns the columns
    /// written and the rows dropped.
    fn write(
        rows: &[TraceRow],
        columns: &TraceColumns,
        every: u64,
        capacity: usize,
    ) -> (Vec<Vec<f64>>, u64) {
        let mut table = vec![MaybeUninit::new(f64::NAN); capacity * columns.len()];
        let mut w = ColumnWriter::new(columns.clone(), every, capacity, &mut table).unwrap();
        for r in rows {
            w.push(r);
        }
        let (n, dropped) = w.finish();
        // SAFETY: every slot was initialised (to NaN, then perhaps to its value).
        let table: Vec<f64> = table.iter().map(|v| unsafe { v.assume_init() }).collect();
        let got = table
            .chunks_exact(capacity.max(1))
            .map(|c| c[..n].to_vec())
            .collect();
        (got, dropped)
    }

    #[test]
    fn the_table_holds_the_logged_rows_across_blocks_bit_for_bit() {
        const EXTRA: ColumnGroup =
            ColumnGroup::of_row(&["t_twice"], |row, out| out[0] = 2.0 * row.t);
        // 600 steps: more than two blocks of rows, with a partial last block; steps that are
        // and are not a multiple of `every` (the last row pending, then written).
        let trace = trace(600);
        for columns in [
            TraceColumns::default(),
            TraceColumns::new(&[BASE_COLUMNS, EXTRA]),
        ] {
            for every in [0, 1, 7, 600, 1000] {
                let capacity = ColumnWriter::rows_for(600, every);
                assert_eq!(capacity, trace.logged_rows(every).count(), "every {every}");
                let (got, dropped) = write(&trace.rows, &columns, every, capacity);
                // Bit for bit (the values include no NaN, so == is exact here).
                assert_eq!(got, expected(&trace.rows, &columns, every), "every {every}");
                assert_eq!(dropped, 0);
                // A run cut short (diverged) fills the head of each column only.
                let cut = &trace.rows[..300];
                let (got, _) = write(cut, &columns, every, capacity);
                assert_eq!(got, expected(cut, &columns, every), "cut, every {every}");
            }
        }
    }

    #[test]
    fn a_full_table_drops_rows_and_a_wrong_size_is_refused() {
        let trace = trace(20);
        let columns = TraceColumns::default();
        let (got, dropped) = write(&trace.rows, &columns, 1, 5);
        assert_eq!(got, expected(&trace.rows[..5], &columns, 1));
        assert_eq!(dropped, 16);
        let mut table = vec![MaybeUninit::new(0.0); 10];
        let e = ColumnWriter::new(columns, 1, 5, &mut table).unwrap_err();
        assert_eq!((e.want, e.got), (5 * TRACE_WIDTH, 10));
    }

    const TRACE_WIDTH: usize = crate::sim::TRACE_COLUMNS.len();
}
